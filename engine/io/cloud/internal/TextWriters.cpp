// PLY and PCD writers (binary by default, or ascii) and the XYZ text writer.
//
// PLY/PCD headers are written from the first chunk and rewritten at finish() with the real
// point count; a comment line absorbs the difference in digits, so the header keeps its length
// and the patch fits in place while the points stream.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "io/cloud/internal/Fields.hpp"
#include "io/cloud/internal/Formats.hpp"

namespace traverse::cloudio {
namespace {

constexpr std::size_t kHeaderSlack = 48;  // room for two 20-digit counts

// One output column: how to fetch it from a chunk and how to store it.
struct Column {
  std::string name;
  Scalar type;
  int source;  // 0-2 position axis, then the Target of the field
};

std::vector<Column> columnsFor(std::uint32_t f, bool doubleXyz, const std::string& scalarName,
                               bool packedRgb) {
  const Scalar xyz = doubleXyz ? Scalar::F64 : Scalar::F32;
  std::vector<Column> c = {{"x", xyz, kX}, {"y", xyz, kY}, {"z", xyz, kZ}};
  if (f & kIntensity) c.push_back({"intensity", Scalar::F32, kTIntensity});
  if (f & kRing) c.push_back({"ring", Scalar::U16, kTRing});
  if (f & kTime) c.push_back({"time", Scalar::F32, kTTime});
  if (f & kPoseId) c.push_back({"pose_id", Scalar::U32, kTPoseId});
  if (f & kLabel) c.push_back({"label", packedRgb ? Scalar::U32 : Scalar::U16, kTLabel});
  if (f & kPlaneId) c.push_back({"plane_id", Scalar::I32, kTPlaneId});
  if (f & kScalar) {
    std::string n;
    for (char ch : scalarName) n += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') ? ch : '_';
    if (n.empty() || targetForName(n) != kNone) n = "scalar_" + n;
    if (n == "scalar_") n = "scalar";
    c.push_back({n, Scalar::F32, kTScalar});
  }
  if (f & kNormal) {
    c.push_back({packedRgb ? "normal_x" : "nx", Scalar::F32, kNx});
    c.push_back({packedRgb ? "normal_y" : "ny", Scalar::F32, kNy});
    c.push_back({packedRgb ? "normal_z" : "nz", Scalar::F32, kNz});
  }
  if (f & kColor) {
    if (packedRgb) {
      c.push_back({"rgb", Scalar::F32, kRgbPacked});
    } else {
      c.push_back({"red", Scalar::U8, kR});
      c.push_back({"green", Scalar::U8, kG});
      c.push_back({"blue", Scalar::U8, kB});
    }
  }
  return c;
}

// Value of column `src` for point i (world coordinates for positions).
double valueOf(const PointCloud& c, std::size_t i, int src) {
  switch (src) {
    case kX: case kY: case kZ:
      return c.origin[src] + static_cast<double>(c.positions[i][src]);
    case kTIntensity: return c.intensity.empty() ? 0.0 : c.intensity[i];
    case kTRing: return c.ring.empty() ? 0.0 : c.ring[i];
    case kTTime: return c.time.empty() ? 0.0 : c.time[i];
    case kTPoseId: return c.poseId.empty() ? 0.0 : c.poseId[i];
    case kTLabel: return c.label.empty() ? 0.0 : c.label[i];
    case kTPlaneId: return c.planeId.empty() ? 0.0 : c.planeId[i];
    case kTScalar: return c.scalar.empty() ? 0.0 : c.scalar[i];
    case kR: return c.color.empty() ? 0.0 : c.color[i].r;
    case kG: return c.color.empty() ? 0.0 : c.color[i].g;
    case kB: return c.color.empty() ? 0.0 : c.color[i].b;
    case kNx: case kNy: case kNz:
      return c.normal.empty() ? 0.0 : c.normal[i][src - kNx];
    case kRgbPacked: {
      if (c.color.empty()) return 0.0;
      const Rgb& k = c.color[i];
      return static_cast<double>((std::uint32_t{k.r} << 16) | (std::uint32_t{k.g} << 8) | k.b);
    }
    default: return 0.0;
  }
}

void storeScalar(std::uint8_t* p, Scalar s, double v, bool rgbBits) {
  switch (s) {
    case Scalar::U8: { auto x = static_cast<std::uint8_t>(v); std::memcpy(p, &x, 1); break; }
    case Scalar::U16: { auto x = static_cast<std::uint16_t>(v); std::memcpy(p, &x, 2); break; }
    case Scalar::I32: { auto x = static_cast<std::int32_t>(v); std::memcpy(p, &x, 4); break; }
    case Scalar::U32: { auto x = static_cast<std::uint32_t>(v); std::memcpy(p, &x, 4); break; }
    case Scalar::F32: {
      if (rgbBits) {
        auto x = static_cast<std::uint32_t>(v);
        std::memcpy(p, &x, 4);
      } else {
        auto x = static_cast<float>(v);
        std::memcpy(p, &x, 4);
      }
      break;
    }
    case Scalar::F64: std::memcpy(p, &v, 8); break;
    default: break;
  }
}

int formatValue(char* out, std::size_t n, Scalar s, double v, bool rgbBits) {
  if (rgbBits) return std::snprintf(out, n, "%u", static_cast<unsigned>(v));
  switch (s) {
    case Scalar::F32: return std::snprintf(out, n, "%.9g", static_cast<double>(static_cast<float>(v)));
    case Scalar::F64: return std::snprintf(out, n, "%.17g", v);
    case Scalar::I32: return std::snprintf(out, n, "%d", static_cast<int>(v));
    default: return std::snprintf(out, n, "%u", static_cast<unsigned>(v));
  }
}

// Shared by PLY and PCD: header from the first chunk, rows binary or ascii.
class TableWriter : public FormatWriter {
 public:
  TableWriter(std::uint32_t fields, const CloudWriteOptions& o, bool pcd)
      : fields_(fields), binary_(o.binary), pcd_(pcd) {}

  Status begin(Output& out, const PointCloud& first) override {
    // Doubles only where floats would lose precision (beyond 1 km, like the readers' origin
    // rule): float files are what most tools expect.
    const Bounds b = first.bounds();
    const bool doubleXyz = !b.empty() && std::max(b.min.cwiseAbs().maxCoeff(),
                                                  b.max.cwiseAbs().maxCoeff()) >= 1000.0;
    columns_ = columnsFor(fields_, doubleXyz, first.scalarName, pcd_);
    headerLength_ = header(0, 0).size() + kHeaderSlack;
    out.put(paddedHeader(0));
    return out.status();
  }

  Status write(Output& out, const PointCloud& c) override {
    if (binary_) {
      std::size_t stride = 0;
      for (const auto& col : columns_) stride += scalarSize(col.type);
      row_.resize(stride * c.size());
      std::uint8_t* p = row_.data();
      for (std::size_t i = 0; i < c.size(); ++i) {
        for (const auto& col : columns_) {
          storeScalar(p, col.type, valueOf(c, i, col.source), col.source == kRgbPacked);
          p += scalarSize(col.type);
        }
      }
      out.write(row_.data(), row_.size());
    } else {
      std::string text;
      text.reserve(c.size() * 16 * columns_.size());
      char buf[64];
      for (std::size_t i = 0; i < c.size(); ++i) {
        for (std::size_t k = 0; k < columns_.size(); ++k) {
          const auto& col = columns_[k];
          const int n = formatValue(buf, sizeof buf, col.type, valueOf(c, i, col.source),
                                    col.source == kRgbPacked);
          if (k) text += ' ';
          text.append(buf, static_cast<std::size_t>(n));
        }
        text += '\n';
      }
      out.put(text);
    }
    return out.status();
  }

  Status finish(Output& out, std::uint64_t points) override {
    const std::string h = paddedHeader(points);
    out.patch(0, h.data(), h.size());
    return out.status();
  }

 protected:
  virtual std::string header(std::uint64_t points, std::size_t pad) const = 0;
  std::string paddedHeader(std::uint64_t points) const {
    const std::size_t bare = header(points, 0).size();
    return header(points, headerLength_ - bare);
  }

  std::uint32_t fields_;
  bool binary_;
  bool pcd_;
  std::vector<Column> columns_;
  std::size_t headerLength_ = 0;
  std::vector<std::uint8_t> row_;
};

class PlyWriter final : public TableWriter {
 public:
  PlyWriter(std::uint32_t f, const CloudWriteOptions& o) : TableWriter(f, o, false) {}

 private:
  std::string header(std::uint64_t points, std::size_t pad) const override {
    std::string h = "ply\nformat ";
    h += binary_ ? (hostIsLittleEndian() ? "binary_little_endian" : "binary_big_endian") : "ascii";
    h += " 1.0\ncomment written by Traverse" + std::string(pad, ' ') + "\n";
    h += "element vertex " + std::to_string(points) + "\n";
    for (const auto& c : columns_) h += std::string("property ") + plyScalarName(c.type) + " " + c.name + "\n";
    return h + "end_header\n";
  }
};

class PcdWriter final : public TableWriter {
 public:
  PcdWriter(std::uint32_t f, const CloudWriteOptions& o) : TableWriter(f, o, true) {}

 private:
  std::string header(std::uint64_t points, std::size_t pad) const override {
    std::string names, sizes, types, counts;
    for (const auto& c : columns_) {
      names += " " + c.name;
      sizes += " " + std::to_string(scalarSize(c.type));
      const bool f = c.type == Scalar::F32 || c.type == Scalar::F64;
      types += f ? " F" : (c.type == Scalar::I32 ? " I" : " U");
      counts += " 1";
    }
    const std::string n = std::to_string(points);
    return "# .PCD v0.7 - Point Cloud Data file format, written by Traverse" + std::string(pad, ' ') +
           "\nVERSION 0.7\nFIELDS" + names + "\nSIZE" + sizes + "\nTYPE" + types + "\nCOUNT" + counts +
           "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA " +
           (binary_ ? "binary" : "ascii") + "\n";
  }
};

// "x y z [intensity]" with 6 decimals; commas for .csv.
class XyzWriter final : public FormatWriter {
 public:
  XyzWriter(std::uint32_t f, char sep) : intensity_((f & kIntensity) != 0), sep_(sep) {}
  Status begin(Output& out, const PointCloud&) override { return out.status(); }
  Status write(Output& out, const PointCloud& c) override {
    std::string text;
    text.reserve(c.size() * 48);
    char buf[160];
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d w = c.world(i);
      int n = std::snprintf(buf, sizeof buf, "%.6f%c%.6f%c%.6f", w.x(), sep_, w.y(), sep_, w.z());
      if (intensity_) {
        n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "%c%.6f", sep_,
                           c.intensity.empty() ? 0.0 : static_cast<double>(c.intensity[i]));
      }
      text.append(buf, static_cast<std::size_t>(n));
      text += '\n';
    }
    out.put(text);
    return out.status();
  }
  Status finish(Output& out, std::uint64_t) override { return out.status(); }

 private:
  bool intensity_;
  char sep_;
};

}  // namespace

WriterPtr makePlyWriter(std::uint32_t f, const CloudWriteOptions& o) {
  return std::make_unique<PlyWriter>(f, o);
}
WriterPtr makePcdWriter(std::uint32_t f, const CloudWriteOptions& o) {
  return std::make_unique<PcdWriter>(f, o);
}
WriterPtr makeXyzWriter(std::uint32_t f, char separator) {
  return std::make_unique<XyzWriter>(f, separator);
}

}  // namespace traverse::cloudio
