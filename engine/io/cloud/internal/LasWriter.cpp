// LAS writer: LAS 1.2 point format 3 or LAS 1.4 point format 7, no VLRs. The offset is chosen
// from the expected bounds (or the first chunk), the scale is the requested resolution unless
// the bounds need a coarser one to fit 32-bit integers; bounds and counts are patched at the end.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>

#include "io/cloud/internal/Fields.hpp"
#include "io/cloud/internal/Formats.hpp"
#include "io/cloud/internal/LasFormat.hpp"

namespace traverse::cloudio {

namespace {
template <class T>
void put(std::string& s, std::size_t at, T v) {
  std::memcpy(&s[at], &v, sizeof(T));
}
void putString(std::string& s, std::size_t at, const std::string& v, std::size_t n) {
  std::memcpy(&s[at], v.data(), std::min(n, v.size()));
}
}  // namespace

std::string encodeLasHeader(const LasHeader& h) {
  std::string s(LasHeader::sizeFor(h.versionMinor), '\0');
  std::memcpy(&s[0], "LASF", 4);
  put(s, 4, h.fileSourceId);
  put(s, 6, h.globalEncoding);
  s[24] = static_cast<char>(h.versionMajor);
  s[25] = static_cast<char>(h.versionMinor);
  putString(s, 26, h.systemId, 32);
  putString(s, 58, h.software, 32);
  put(s, 90, h.creationDay);
  put(s, 92, h.creationYear);
  put(s, 94, static_cast<std::uint16_t>(s.size()));
  put(s, 96, h.pointOffset);
  put(s, 100, h.vlrCount);
  s[104] = static_cast<char>(h.pointFormat);
  put(s, 105, h.recordLength);
  put(s, 107, h.legacyCount);
  for (int i = 0; i < 5; ++i) put(s, 111 + 4 * i, h.legacyByReturn[i]);
  for (int i = 0; i < 3; ++i) {
    put(s, 131 + 8 * i, h.scale[i]);
    put(s, 155 + 8 * i, h.offset[i]);
    put(s, 179 + 16 * i, h.max[i]);
    put(s, 187 + 16 * i, h.min[i]);
  }
  if (h.versionMinor >= 3) put(s, 227, h.waveformStart);
  if (h.versionMinor >= 4) {
    put(s, 235, h.evlrStart);
    put(s, 243, h.evlrCount);
    put(s, 247, h.count);
    for (int i = 0; i < 15; ++i) put(s, 255 + 8 * i, h.byReturn[i]);
  }
  return s;
}

namespace {

class LasWriter final : public FormatWriter {
 public:
  LasWriter(std::uint32_t fields, const CloudWriteOptions& o) : fields_(fields), options_(o) {
    h_.versionMinor = o.lasVersionMinor >= 4 ? 4 : 2;
    h_.pointFormat = h_.versionMinor == 4 ? 7 : 3;
    h_.recordLength = lasRecordLength(h_.pointFormat);
    h_.headerSize = LasHeader::sizeFor(h_.versionMinor);
    h_.pointOffset = h_.headerSize;
    h_.systemId = "Traverse";
    h_.software = "Traverse 0.1";
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    h_.creationDay = static_cast<std::uint16_t>(tm.tm_yday + 1);
    h_.creationYear = static_cast<std::uint16_t>(tm.tm_year + 1900);
    lo_.fill(std::numeric_limits<std::int32_t>::max());
    hi_.fill(std::numeric_limits<std::int32_t>::lowest());
  }

  Status begin(Output& out, const PointCloud& first) override {
    if (!(options_.lasScale > 0) || !std::isfinite(options_.lasScale)) {
      return Error::invalid(out.path() + ": the LAS scale must be a positive number of metres");
    }
    Bounds b = options_.bounds;
    if (b.empty()) b = first.bounds();
    for (int k = 0; k < 3; ++k) {
      double scale = options_.lasScale;
      if (!b.empty()) {
        h_.offset[k] = std::round(0.5 * (b.min[k] + b.max[k]));
        const double half = 0.5 * (b.max[k] - b.min[k]) + 1.0;
        while (half / scale > 2.0e9) scale *= 10.0;  // keep 32-bit integers
      }
      h_.scale[k] = scale;
    }
    out.put(encodeLasHeader(h_));
    return out.status();
  }

  Status write(Output& out, const PointCloud& c) override {
    const std::size_t len = h_.recordLength;
    rows_.assign(len * c.size(), 0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      std::uint8_t* q = rows_.data() + i * len;
      const Eigen::Vector3d w = c.world(i);
      for (int k = 0; k < 3; ++k) {
        const double v = std::round((w[k] - h_.offset[k]) / h_.scale[k]);
        if (!(std::fabs(v) <= 2147483647.0)) {
          return Error::invalid(out.path() + ": point " + std::to_string(count_ + i) +
                                " lies too far from the LAS offset for a " +
                                std::to_string(h_.scale[k]) + " m scale");
        }
        const auto x = static_cast<std::int32_t>(v);
        lo_[k] = std::min(lo_[k], x);
        hi_[k] = std::max(hi_[k], x);
        std::memcpy(q + 4 * k, &x, 4);
      }
      encodeAttributes(c, i, q);
    }
    count_ += c.size();
    out.write(rows_.data(), rows_.size());
    return out.status();
  }

  Status finish(Output& out, std::uint64_t points) override {
    h_.count = points;
    h_.byReturn[0] = points;
    if (h_.pointFormat < 6) {
      if (points > std::numeric_limits<std::uint32_t>::max()) {
        return Error::invalid(out.path() + ": LAS 1.2 holds at most 4,294,967,295 points; " +
                              "write LAS 1.4 instead");
      }
      h_.legacyCount = static_cast<std::uint32_t>(points);
      h_.legacyByReturn[0] = h_.legacyCount;
    }
    for (int k = 0; k < 3; ++k) {
      h_.min[k] = points ? lo_[k] * h_.scale[k] + h_.offset[k] : 0.0;
      h_.max[k] = points ? hi_[k] * h_.scale[k] + h_.offset[k] : 0.0;
    }
    const std::string bytes = encodeLasHeader(h_);
    out.patch(0, bytes.data(), bytes.size());
    return out.status();
  }

 private:
  void encodeAttributes(const PointCloud& c, std::size_t i, std::uint8_t* q) const {
    const bool v14 = h_.pointFormat >= 6;
    if ((fields_ & kIntensity) && !c.intensity.empty()) {
      const float f = c.intensity[i];
      const auto v = static_cast<std::uint16_t>(std::clamp(std::round(f == f ? f : 0.0f), 0.0f, 65535.0f));
      std::memcpy(q + 12, &v, 2);
    }
    q[14] = v14 ? 0x11 : 0x09;  // return 1 of 1
    if ((fields_ & kLabel) && !c.label.empty()) {
      q[v14 ? 16 : 15] = static_cast<std::uint8_t>(std::min<unsigned>(c.label[i], v14 ? 255 : 31));
    }
    if ((fields_ & kTime) && !c.time.empty()) {
      const double t = c.time[i];
      std::memcpy(q + lasTimeOffset(h_.pointFormat), &t, 8);
    }
    if ((fields_ & kColor) && !c.color.empty()) {
      const Rgb& k = c.color[i];
      const std::uint16_t rgb[3] = {static_cast<std::uint16_t>(k.r * 257),
                                    static_cast<std::uint16_t>(k.g * 257),
                                    static_cast<std::uint16_t>(k.b * 257)};
      std::memcpy(q + lasRgbOffset(h_.pointFormat), rgb, 6);
    }
  }

  std::uint32_t fields_;
  CloudWriteOptions options_;
  LasHeader h_;
  std::array<std::int32_t, 3> lo_{}, hi_{};
  std::uint64_t count_ = 0;
  std::vector<std::uint8_t> rows_;
};

}  // namespace

WriterPtr makeLasWriter(std::uint32_t fields, const CloudWriteOptions& options) {
  return std::make_unique<LasWriter>(fields, options);
}

}  // namespace traverse::cloudio
