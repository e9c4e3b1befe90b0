// LAS reader: 1.0-1.4 uncompressed, point formats 0-10. Coordinates are the scaled integers
// plus the header offsets, kept in double until the origin (the first point, rounded) is
// subtracted. LAZ (point-format bit 7, or a LASzip VLR) is refused with a clear message.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/cloud/internal/Fields.hpp"
#include "io/cloud/internal/Formats.hpp"
#include "io/cloud/internal/LasFormat.hpp"

namespace traverse::cloudio {
namespace {

template <class T>
T le(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

std::string fixedString(const std::uint8_t* p, std::size_t n) {
  std::string s(reinterpret_cast<const char*>(p), n);
  s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

class LasReader final : public FormatReader {
 public:
  explicit LasReader(std::unique_ptr<Input> in) : in_(std::move(in)) {}
  Status parseHeader();
  const CloudFileInfo& info() const override { return info_; }
  Status stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) override;
  std::string describeExtra() const override;

 private:
  Error bad(const std::string& what) const { return Error::format(in_->name() + ": " + what); }
  Status decodeFixed(const std::uint8_t* b);
  Status checkVlrs();
  Status inspectFirstRecords();
  Error laz() const {
    return Error::unsupported(in_->name() + " is LAZ-compressed; this build reads LAS only — "
                              "decompress it with laszip or pdal first");
  }

  std::unique_ptr<Input> in_;
  CloudFileInfo info_;
  LasHeader h_;
  int format_ = 0;
  int colorShift_ = 8;  // 16-bit colours to 8 bits (0 when the file holds 8-bit values)
};

Status LasReader::decodeFixed(const std::uint8_t* b) {
  if (std::memcmp(b, "LASF", 4) != 0) return bad("not a LAS file (no LASF signature)");
  h_.fileSourceId = le<std::uint16_t>(b + 4);
  h_.globalEncoding = le<std::uint16_t>(b + 6);
  h_.versionMajor = b[24];
  h_.versionMinor = b[25];
  h_.systemId = fixedString(b + 26, 32);
  h_.software = fixedString(b + 58, 32);
  h_.creationDay = le<std::uint16_t>(b + 90);
  h_.creationYear = le<std::uint16_t>(b + 92);
  h_.headerSize = le<std::uint16_t>(b + 94);
  h_.pointOffset = le<std::uint32_t>(b + 96);
  h_.vlrCount = le<std::uint32_t>(b + 100);
  h_.pointFormat = b[104];
  h_.recordLength = le<std::uint16_t>(b + 105);
  h_.legacyCount = le<std::uint32_t>(b + 107);
  for (int i = 0; i < 5; ++i) h_.legacyByReturn[i] = le<std::uint32_t>(b + 111 + 4 * i);
  for (int i = 0; i < 3; ++i) {
    h_.scale[i] = le<double>(b + 131 + 8 * i);
    h_.offset[i] = le<double>(b + 155 + 8 * i);
    h_.max[i] = le<double>(b + 179 + 16 * i);
    h_.min[i] = le<double>(b + 187 + 16 * i);
  }
  h_.count = h_.legacyCount;
  if (h_.versionMajor != 1 || h_.versionMinor > 4) {
    return Error::unsupported(in_->name() + ": LAS version " + std::to_string(h_.versionMajor) +
                              "." + std::to_string(h_.versionMinor) + " is not supported");
  }
  if (h_.versionMinor >= 3 && h_.headerSize >= 235) h_.waveformStart = le<std::uint64_t>(b + 227);
  if (h_.versionMinor >= 4 && h_.headerSize >= 375) {
    h_.evlrStart = le<std::uint64_t>(b + 235);
    h_.evlrCount = le<std::uint32_t>(b + 243);
    h_.count = le<std::uint64_t>(b + 247);
    for (int i = 0; i < 15; ++i) h_.byReturn[i] = le<std::uint64_t>(b + 255 + 8 * i);
    if (h_.count == 0 && h_.legacyCount != 0) h_.count = h_.legacyCount;
  }
  return {};
}

Status LasReader::checkVlrs() {
  std::uint64_t at = h_.headerSize;
  for (std::uint32_t i = 0; i < h_.vlrCount && i < 65535; ++i) {
    std::uint8_t v[54];
    if (!in_->seek(at) || in_->read(v, 54) != 54 || at + 54 > h_.pointOffset) {
      if (in_->size() < h_.pointOffset) return bad("the file ends inside its VLRs (truncated)");
      return bad("VLR " + std::to_string(i) + " runs past the point data offset");
    }
    const std::string user = fixedString(v + 2, 16);
    if (user == "laszip encoded" && le<std::uint16_t>(v + 18) == 22204) return laz();
    at += 54 + le<std::uint16_t>(v + 20);
  }
  return {};
}

Status LasReader::parseHeader() {
  info_.format = CloudFormat::Las;
  info_.fileSize = in_->size();
  std::uint8_t b[375] = {};
  const std::size_t got = in_->read(b, sizeof(b));
  if (got < 227) return bad("the LAS header is truncated (" + std::to_string(got) + " bytes)");
  TRAVERSE_TRY(decodeFixed(b));
  if (h_.headerSize < 227) {
    return bad("the LAS header size " + std::to_string(h_.headerSize) + " is too small");
  }
  if (h_.headerSize > got && h_.headerSize <= 375) return bad("the LAS header is truncated");
  if ((h_.pointFormat & 0xC0) != 0) return laz();  // LASzip marks compressed formats so
  TRAVERSE_TRY(checkVlrs());
  format_ = h_.pointFormat & 0x3F;
  const std::uint16_t minLen = lasRecordLength(format_);
  if (minLen == 0) {
    return Error::unsupported(in_->name() + ": LAS point format " + std::to_string(format_) +
                              " is not supported");
  }
  if (h_.recordLength < minLen) {
    return bad("point format " + std::to_string(format_) + " needs records of at least " +
               std::to_string(minLen) + " bytes, the header says " + std::to_string(h_.recordLength));
  }
  if (h_.pointOffset < h_.headerSize || h_.pointOffset > in_->size()) {
    return bad("the point data offset " + std::to_string(h_.pointOffset) + " lies outside the file");
  }
  for (double s : h_.scale) {
    if (!(s > 0) || !std::isfinite(s)) return bad("the LAS header has an invalid scale factor");
  }
  const std::uint64_t room = (in_->size() - h_.pointOffset) / h_.recordLength;
  if (h_.count > room) {
    return bad("the header announces " + std::to_string(h_.count) + " points but the file holds " +
               "only " + std::to_string(room) + " (truncated)");
  }
  info_.formatDetail = "LAS " + std::to_string(h_.versionMajor) + "." +
                       std::to_string(h_.versionMinor) + " point format " + std::to_string(format_);
  info_.pointCount = static_cast<std::size_t>(h_.count);
  info_.fields = kIntensity | kLabel | (lasHasTime(format_) ? kTime : 0u) |
                 (lasHasRgb(format_) ? kColor : 0u);
  info_.fileFields = {"X", "Y", "Z", "intensity", "return", "classification", "scan_angle",
                      "user_data", "point_source_id"};
  if (lasHasTime(format_)) info_.fileFields.push_back("gps_time");
  if (lasHasRgb(format_)) info_.fileFields.insert(info_.fileFields.end(), {"red", "green", "blue"});
  if (format_ == 8 || format_ == 10) info_.fileFields.push_back("nir");
  if (h_.count > 0) TRAVERSE_TRY(inspectFirstRecords());
  if (h_.count > 0) {
    info_.bounds.min = {h_.min[0], h_.min[1], h_.min[2]};
    info_.bounds.max = {h_.max[0], h_.max[1], h_.max[2]};
  }
  return {};
}

// GPS times (adjusted standard, ~1e9 s, or GPS week seconds, ~1e5) do not fit a float, so
// the time field holds seconds from the first point's whole second when times are large.
// Many writers store 8-bit colours in LAS's 16-bit fields: when the first records' colours
// all fit in 8 bits, they are taken as they are instead of the top byte.
Status LasReader::inspectFirstRecords() {
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(h_.count, 4096));
  std::vector<std::uint8_t> rec(n * h_.recordLength);
  if (!in_->seek(h_.pointOffset) || in_->read(rec.data(), rec.size()) != rec.size()) {
    return bad("the first point records are truncated");
  }
  if (lasHasTime(format_)) {
    const double t0 = le<double>(rec.data() + lasTimeOffset(format_));
    if (std::isfinite(t0) && std::fabs(t0) >= 1e5) info_.timeBase = std::floor(t0);
  }
  if (lasHasRgb(format_)) {
    std::uint16_t top = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        top = std::max(top, le<std::uint16_t>(rec.data() + i * h_.recordLength +
                                              lasRgbOffset(format_) + 2 * k));
      }
    }
    colorShift_ = top <= 255 ? 0 : 8;
  }
  return {};
}

Status LasReader::stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) {
  in_->seek(h_.pointOffset);
  StreamTicker tick(p, *in_, "reading LAS");
  std::array<bool, kTargetCount> present{};
  present[kX] = present[kY] = present[kZ] = present[kTIntensity] = present[kTLabel] = true;
  const bool hasTime = lasHasTime(format_), hasRgb = lasHasRgb(format_);
  present[kTTime] = hasTime;
  present[kR] = present[kG] = present[kB] = hasRgb;
  ChunkBuilder out(present, {}, sink, chunkPoints);
  const std::size_t stride = h_.recordLength;
  const std::size_t rowsPerBlock = std::max<std::size_t>(1, (4u << 20) / stride);
  std::vector<std::uint8_t> block(rowsPerBlock * stride);
  const int tOff = lasTimeOffset(format_), cOff = lasRgbOffset(format_);
  const int classOff = format_ >= 6 ? 16 : 15;
  const std::uint8_t classMask = format_ >= 6 ? 0xFF : 0x1F;
  const double tBase = info_.timeBase;
  PointValues v{};
  for (std::uint64_t done = 0; done < h_.count;) {
    const auto rows = static_cast<std::size_t>(std::min<std::uint64_t>(rowsPerBlock, h_.count - done));
    const std::size_t full = in_->read(block.data(), rows * stride) / stride;
    for (std::size_t r = 0; r < full; ++r) {
      const std::uint8_t* q = block.data() + r * stride;
      for (int k = 0; k < 3; ++k) v[kX + k] = le<std::int32_t>(q + 4 * k) * h_.scale[k] + h_.offset[k];
      v[kTIntensity] = le<std::uint16_t>(q + 12);
      v[kTLabel] = q[classOff] & classMask;
      if (hasTime) v[kTTime] = le<double>(q + tOff) - tBase;
      if (hasRgb) {
        for (int k = 0; k < 3; ++k) v[kR + k] = le<std::uint16_t>(q + cOff + 2 * k) >> colorShift_;
      }
      TRAVERSE_TRY(out.add(v));
    }
    if (full < rows) {
      return bad("the file ends after " + std::to_string(done + full) + " of " +
                 std::to_string(h_.count) + " points (truncated)");
    }
    done += rows;
    TRAVERSE_TRY(tick.tick());
  }
  TRAVERSE_TRY(out.flush());
  p.report(1.0, "reading LAS");
  return {};
}

std::string LasReader::describeExtra() const {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "LAS version:   %d.%d, point format %d, record length %u bytes\n"
                "scale:         %g %g %g\n"
                "offset:        %.3f %.3f %.3f\n"
                "system id:     %s\n"
                "software:      %s\n"
                "created:       day %u of %u\n",
                h_.versionMajor, h_.versionMinor, format_, h_.recordLength, h_.scale[0], h_.scale[1],
                h_.scale[2], h_.offset[0], h_.offset[1], h_.offset[2], h_.systemId.c_str(),
                h_.software.c_str(), h_.creationDay, h_.creationYear);
  std::string s(buf);
  if (lasHasRgb(format_)) {
    s += colorShift_ ? "colour:        16-bit\n" : "colour:        8-bit values in 16-bit fields\n";
  }
  if (info_.timeBase != 0.0) {
    std::snprintf(buf, sizeof(buf), "time base:     %.6f s (time field = GPS time - base)\n",
                  info_.timeBase);
    s += buf;
  }
  return s;
}

}  // namespace

Result<ReaderPtr> openLasReader(std::unique_ptr<Input> in) {
  auto r = std::make_unique<LasReader>(std::move(in));
  TRAVERSE_TRY(r->parseHeader());
  return ReaderPtr(std::move(r));
}

}  // namespace traverse::cloudio
