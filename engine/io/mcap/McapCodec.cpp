#include "io/mcap/McapCodec.hpp"

#include <zstd.h>

#include <algorithm>
#include <limits>

#include "io/bag/ChunkCodec.hpp"
#include "io/mcap/McapFormat.hpp"

namespace traverse::mcap {
namespace format {

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  static const auto table = [] {
    std::vector<std::uint32_t> t(256);
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

}  // namespace format

namespace codec {
namespace {

Result<std::vector<std::uint8_t>> zstdDecompress(const std::uint8_t* in, std::size_t size,
                                                 std::uint64_t declared) {
  ZSTD_DStream* stream = ZSTD_createDStream();
  if (!stream) return Error::io("cannot allocate a zstd decoder");
  std::vector<std::uint8_t> out;
  ZSTD_inBuffer input{in, size, 0};
  std::size_t produced = 0;
  std::size_t last = 1;
  while (true) {
    // Grow the buffer as output arrives, never beyond the declared size (+1 to see overruns).
    const std::size_t cap = static_cast<std::size_t>(
        std::min<std::uint64_t>(declared + 1, std::max<std::size_t>(out.size() * 2, 1 << 16)));
    if (out.size() < cap) out.resize(cap);
    ZSTD_outBuffer output{out.data(), out.size(), produced};
    last = ZSTD_decompressStream(stream, &output, &input);
    produced = output.pos;
    if (ZSTD_isError(last)) {
      ZSTD_freeDStream(stream);
      return Error::format(std::string("the zstd stream is damaged (") + ZSTD_getErrorName(last) +
                           ")");
    }
    if (produced > declared) break;
    if (last == 0 && input.pos == input.size) break;                  // frame(s) complete
    if (input.pos == input.size && output.pos < output.size) break;  // input exhausted
  }
  ZSTD_freeDStream(stream);
  if (produced > declared) return Error::format("the zstd stream holds more than the chunk declares");
  if (last != 0) return Error::format("the zstd stream is cut short");
  out.resize(produced);
  return out;
}

}  // namespace

Result<std::vector<std::uint8_t>> decompress(const std::string& compression,
                                             const std::uint8_t* in, std::size_t size,
                                             std::uint64_t declared) {
  Result<std::vector<std::uint8_t>> out = std::vector<std::uint8_t>();
  if (compression.empty() || compression == "none") {
    out = std::vector<std::uint8_t>(in, in + size);
  } else if (compression == "zstd") {
    out = zstdDecompress(in, size, declared);
  } else if (compression == "lz4") {
    if (declared > std::numeric_limits<std::uint32_t>::max()) {
      return Error::unsupported("an lz4 chunk of over 4 GiB is not read");
    }
    auto d = bag::decompressChunk("lz4", in, size, static_cast<std::uint32_t>(declared));
    if (!d) return d.error();
    if (!d->complete) return Error::format("the lz4 stream is damaged (" + d->problem + ")");
    out = std::move(d->bytes);
  } else {
    return Error::unsupported("chunk compression '" + compression +
                              "' is not read (none, lz4 and zstd are)");
  }
  if (!out) return out;
  if (out->size() != declared) {
    return Error::format("the chunk decompresses to " + std::to_string(out->size()) +
                         " bytes, not the " + std::to_string(declared) + " it declares");
  }
  return out;
}

Result<std::vector<std::uint8_t>> compress(const std::string& compression,
                                           const std::uint8_t* in, std::size_t size) {
  if (compression.empty() || compression == "none") return std::vector<std::uint8_t>(in, in + size);
  if (compression == "lz4") return bag::compressChunk("lz4", in, size);
  if (compression == "zstd") {
    std::vector<std::uint8_t> out(ZSTD_compressBound(size));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in, size, 3);
    if (ZSTD_isError(n)) return Error::io(std::string("zstd failed: ") + ZSTD_getErrorName(n));
    out.resize(n);
    return out;
  }
  return Error::invalid("unknown MCAP chunk compression '" + compression +
                        "' (none, lz4 or zstd)");
}

}  // namespace codec
}  // namespace traverse::mcap
