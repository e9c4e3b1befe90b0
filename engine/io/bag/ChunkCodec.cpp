// bz2 via libbz2's streaming API and lz4 via liblz4's frame API (LZ4F_*): both give the good
// prefix of a truncated or damaged stream, which is what recovery of a cut bag needs.
#include "io/bag/ChunkCodec.hpp"

#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>

namespace traverse::bag {
namespace {

std::size_t initialCapacity(std::size_t inSize, std::uint32_t declared) {
  return std::min<std::size_t>(declared, inSize * 8 + 65536);
}

void grow(std::vector<std::uint8_t>& out, std::size_t used, std::uint32_t declared) {
  const std::size_t next = std::min<std::size_t>(declared, std::max<std::size_t>(used * 2, 65536));
  out.resize(std::max(next, used));
}

Decompressed bz2Decompress(const std::uint8_t* in, std::size_t inSize, std::uint32_t declared) {
  Decompressed d;
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) {
    d.complete = false;
    d.problem = "bz2 decoder failed to start";
    return d;
  }
  d.bytes.resize(initialCapacity(inSize, declared));
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(in));
  s.avail_in = static_cast<unsigned>(inSize);
  std::size_t used = 0;
  int rc = BZ_OK;
  while (true) {
    if (used == d.bytes.size()) {
      if (used >= declared) break;
      grow(d.bytes, used, declared);
    }
    s.next_out = reinterpret_cast<char*>(d.bytes.data() + used);
    s.avail_out = static_cast<unsigned>(d.bytes.size() - used);
    rc = BZ2_bzDecompress(&s);
    used = d.bytes.size() - s.avail_out;
    if (rc != BZ_OK) break;
    if (s.avail_in == 0 && s.avail_out != 0) break;  // input exhausted before stream end
  }
  BZ2_bzDecompressEnd(&s);
  d.bytes.resize(used);
  if (rc != BZ_STREAM_END) {
    d.complete = false;
    d.problem = rc == BZ_OK ? "bz2 stream ends early" : "bz2 stream is corrupt";
  }
  return d;
}

Decompressed lz4Decompress(const std::uint8_t* in, std::size_t inSize, std::uint32_t declared) {
  Decompressed d;
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    d.complete = false;
    d.problem = "lz4 decoder failed to start";
    return d;
  }
  d.bytes.resize(initialCapacity(inSize, declared));
  std::size_t used = 0, consumed = 0;
  std::size_t hint = 1;
  while (hint != 0 && consumed < inSize) {
    if (used == d.bytes.size()) {
      if (used >= declared) break;
      grow(d.bytes, used, declared);
    }
    std::size_t outN = d.bytes.size() - used, inN = inSize - consumed;
    hint = LZ4F_decompress(ctx, d.bytes.data() + used, &outN, in + consumed, &inN, nullptr);
    used += outN;
    consumed += inN;
    if (LZ4F_isError(hint)) {
      d.complete = false;
      d.problem = std::string("lz4 stream is corrupt (") + LZ4F_getErrorName(hint) + ")";
      break;
    }
    if (outN == 0 && inN == 0) break;
  }
  LZ4F_freeDecompressionContext(ctx);
  d.bytes.resize(used);
  if (d.complete && hint != 0) {
    d.complete = false;
    d.problem = "lz4 stream ends early";
  }
  return d;
}

}  // namespace

Result<Decompressed> decompressChunk(const std::string& compression, const std::uint8_t* in,
                                     std::size_t inSize, std::uint32_t declaredSize) {
  Decompressed d;
  if (compression == "none") {
    d.bytes.assign(in, in + inSize);
  } else if (compression == "bz2") {
    d = bz2Decompress(in, inSize, declaredSize);
  } else if (compression == "lz4") {
    d = lz4Decompress(in, inSize, declaredSize);
  } else {
    return Error::unsupported("chunk compression '" + compression + "' is not supported");
  }
  if (d.complete && d.bytes.size() != declaredSize) {
    d.complete = false;
    d.problem = "chunk holds " + std::to_string(d.bytes.size()) + " bytes, its header says " +
                std::to_string(declaredSize);
  }
  return d;
}

Result<std::vector<std::uint8_t>> compressChunk(const std::string& compression,
                                                const std::uint8_t* in, std::size_t inSize) {
  std::vector<std::uint8_t> out;
  if (compression == "bz2") {
    unsigned n = static_cast<unsigned>(inSize + inSize / 100 + 600);
    out.resize(n);
    const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &n,
                                            const_cast<char*>(reinterpret_cast<const char*>(in)),
                                            static_cast<unsigned>(inSize), 9, 0, 30);
    if (rc != BZ_OK) return Error::io("bz2 compression failed (code " + std::to_string(rc) + ")");
    out.resize(n);
  } else if (compression == "lz4") {
    LZ4F_preferences_t prefs{};
    // roslz4's frame settings (1 MiB independent blocks, content checksum): its decoder
    // accepts only what its encoder writes.
    prefs.frameInfo.blockSizeID = LZ4F_max1MB;
    prefs.frameInfo.blockMode = LZ4F_blockIndependent;
    prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
    out.resize(LZ4F_compressFrameBound(inSize, &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in, inSize, &prefs);
    if (LZ4F_isError(n)) return Error::io(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
    out.resize(n);
  } else {
    return Error::unsupported("chunk compression '" + compression + "' is not supported");
  }
  return out;
}

}  // namespace traverse::bag
