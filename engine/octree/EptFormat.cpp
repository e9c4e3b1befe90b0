#include "octree/EptFormat.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

namespace traverse::octree {
namespace {

using Json = nlohmann::json;

const std::set<std::string> kTopLevelFields = {
    "bounds", "boundsConforming", "dataType", "hierarchyType", "points",
    "schema", "span",             "srs",      "version"};
// Dimensions the decoder turns into cloud fields; any other is skipped with a warning.
const std::set<std::string> kUsedDimensions = {"X",   "Y",     "Z",    "Intensity", "Classification",
                                               "Red", "Green", "Blue", "GpsTime"};

Result<Bounds> boundsFrom(const Json& j, const char* field) {
  if (!j.contains(field) || !j[field].is_array() || j[field].size() != 6) {
    return Error::format(std::string("ept.json: '") + field + "' must be an array of 6 numbers");
  }
  Bounds b;
  for (int i = 0; i < 6; ++i) {
    const Json& v = j[field][static_cast<std::size_t>(i)];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      return Error::format(std::string("ept.json: '") + field + "' must be an array of 6 numbers");
    }
    (i < 3 ? b.min : b.max)[i % 3] = v.get<double>();
  }
  if ((b.max - b.min).minCoeff() < 0) {
    return Error::format(std::string("ept.json: '") + field + "' has a minimum above its maximum");
  }
  return b;
}

Json boundsJson(const Bounds& b) {
  return Json::array({b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()});
}

const char* typeName(DimType t) {
  switch (t) {
    case DimType::Signed: return "signed";
    case DimType::Unsigned: return "unsigned";
    case DimType::Float: return "float";
  }
  return "float";
}

Result<EptDimension> dimensionFrom(const Json& d, std::size_t index) {
  const std::string where = "ept.json: schema entry " + std::to_string(index);
  if (!d.is_object() || !d.contains("name") || !d["name"].is_string() || !d.contains("type") ||
      !d["type"].is_string() || !d.contains("size") || !d["size"].is_number_integer()) {
    return Error::format(where + " needs a string 'name', a string 'type' and an integer 'size'");
  }
  EptDimension dim;
  dim.name = d["name"].get<std::string>();
  const std::string type = d["type"].get<std::string>();
  const auto size = d["size"].get<std::int64_t>();
  if (type == "signed") {
    dim.type = DimType::Signed;
  } else if (type == "unsigned") {
    dim.type = DimType::Unsigned;
  } else if (type == "float") {
    dim.type = DimType::Float;
  } else {
    return Error::format(where + " ('" + dim.name + "') has type '" + type +
                         "', not signed, unsigned or float");
  }
  const bool sizeOk = dim.type == DimType::Float ? (size == 4 || size == 8)
                                                 : (size == 1 || size == 2 || size == 4 || size == 8);
  if (!sizeOk) {
    return Error::format(where + " ('" + dim.name + "') has size " + std::to_string(size) +
                         ", impossible for a " + type + " value");
  }
  dim.size = static_cast<int>(size);
  for (const char* f : {"scale", "offset"}) {
    if (!d.contains(f)) continue;
    if (!d[f].is_number() || !std::isfinite(d[f].get<double>())) {
      return Error::format(where + " ('" + dim.name + "') has a non-numeric " + f);
    }
  }
  dim.scale = d.value("scale", 1.0);
  dim.offset = d.value("offset", 0.0);
  if (!(dim.scale != 0.0)) return Error::format(where + " ('" + dim.name + "') has scale 0");
  return dim;
}

Status readSchema(const Json& j, EptInfo& info, std::vector<std::string>& warnings) {
  if (!j.contains("schema") || !j["schema"].is_array() || j["schema"].empty()) {
    return Error::format("ept.json: 'schema' must be a non-empty array of dimensions");
  }
  std::vector<std::string> unused;
  for (std::size_t i = 0; i < j["schema"].size(); ++i) {
    auto dim = dimensionFrom(j["schema"][i], i);
    if (!dim) return dim.error();
    if (info.find(dim->name) >= 0) {
      return Error::format("ept.json: dimension '" + dim->name + "' appears twice in the schema");
    }
    if (!kUsedDimensions.count(dim->name)) unused.push_back(dim->name);
    info.schema.push_back(*dim);
  }
  for (const char* axis : {"X", "Y", "Z"}) {
    if (info.find(axis) < 0) {
      return Error::format(std::string("ept.json: the schema has no '") + axis + "' dimension");
    }
  }
  if (!unused.empty()) {
    std::string list;
    for (const auto& n : unused) list += (list.empty() ? "" : ", ") + n;
    warnings.push_back("ept.json: dimensions Traverse does not use are skipped (" + list + ")");
  }
  return {};
}

Status readScalars(const Json& j, EptInfo& info, std::vector<std::string>& warnings) {
  if (!j.contains("points") || !j["points"].is_number_unsigned()) {
    return Error::format("ept.json: 'points' must be a whole number >= 0");
  }
  info.points = j["points"].get<std::uint64_t>();
  if (!j.contains("span") || !j["span"].is_number_integer() || j["span"].get<std::int64_t>() < 1 ||
      j["span"].get<std::int64_t>() > (1 << 20)) {
    return Error::format("ept.json: 'span' must be a whole number from 1 to 1048576");
  }
  info.span = static_cast<int>(j["span"].get<std::int64_t>());
  info.dataType = j.contains("dataType") && j["dataType"].is_string() ? j["dataType"].get<std::string>()
                                                                     : std::string();
  if (info.dataType != "binary" && info.dataType != "laszip" && info.dataType != "zstandard") {
    return Error::format("ept.json: 'dataType' must be binary, laszip or zstandard");
  }
  info.hierarchyType = j.contains("hierarchyType") && j["hierarchyType"].is_string()
                           ? j["hierarchyType"].get<std::string>()
                           : std::string("json");
  if (info.hierarchyType != "json") {
    return Error::unsupported("ept.json: hierarchyType '" + info.hierarchyType +
                              "' is not supported (only json)");
  }
  info.version = j.contains("version") && j["version"].is_string() ? j["version"].get<std::string>()
                                                                   : std::string();
  if (info.version != "1.0.0" && info.version != "1.1.0") {
    warnings.push_back("ept.json: version '" + info.version +
                       "' is not 1.0.0; read as EPT 1.0.0");
  }
  if (j.contains("srs")) {
    if (!j["srs"].is_object()) return Error::format("ept.json: 'srs' must be an object");
    info.srsJson = j["srs"].dump(-1, ' ', false, Json::error_handler_t::replace);
  }
  return {};
}

}  // namespace

std::string EptKey::name() const {
  return std::to_string(d) + "-" + std::to_string(x) + "-" + std::to_string(y) + "-" +
         std::to_string(z);
}

Result<EptKey> EptKey::parse(const std::string& text) {
  std::int64_t v[4] = {0, 0, 0, 0};
  std::size_t pos = 0;
  for (int i = 0; i < 4; ++i) {
    std::size_t end = pos;
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    const bool sepOk = i == 3 ? end == text.size() : (end < text.size() && text[end] == '-');
    if (end == pos || end - pos > 12 || !sepOk) {
      return Error::format("'" + text.substr(0, 40) + "' is not a node key D-X-Y-Z");
    }
    v[i] = std::stoll(text.substr(pos, end - pos));
    pos = end + 1;
  }
  if (v[0] > 40) return Error::format("node key '" + text + "' is deeper than 40 levels");
  const std::int64_t limit = std::int64_t(1) << v[0];
  if (v[1] >= limit || v[2] >= limit || v[3] >= limit) {
    return Error::format("node key '" + text + "' lies outside the cube at its depth");
  }
  return EptKey{static_cast<int>(v[0]), v[1], v[2], v[3]};
}

EptKey EptKey::child(int octant) const {
  return {d + 1, 2 * x + (octant & 1), 2 * y + ((octant >> 1) & 1), 2 * z + ((octant >> 2) & 1)};
}

EptKey EptKey::parent() const {
  if (d <= 0) throw PreconditionError("EptKey::parent of the root");
  return {d - 1, x / 2, y / 2, z / 2};
}

bool EptKey::operator<(const EptKey& o) const {
  if (d != o.d) return d < o.d;
  if (x != o.x) return x < o.x;
  if (y != o.y) return y < o.y;
  return z < o.z;
}

Bounds keyBounds(const Bounds& root, const EptKey& key) {
  const Eigen::Vector3d size = (root.max - root.min) / std::ldexp(1.0, key.d);
  Bounds b;
  b.min = root.min + Eigen::Vector3d(double(key.x), double(key.y), double(key.z)).cwiseProduct(size);
  b.max = b.min + size;
  return b;
}

std::size_t EptInfo::pointSize() const {
  std::size_t n = 0;
  for (const auto& d : schema) n += static_cast<std::size_t>(d.size);
  return n;
}

int EptInfo::find(const std::string& name) const {
  for (std::size_t i = 0; i < schema.size(); ++i) {
    if (schema[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Result<EptInfo> parseEptJson(const std::string& text, std::vector<std::string>& warnings) {
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded()) return Error::format("ept.json is not valid JSON");
  if (!j.is_object()) return Error::format("ept.json is not a JSON object");
  EptInfo info;
  auto bounds = boundsFrom(j, "bounds");
  if (!bounds) return bounds.error();
  info.bounds = *bounds;
  if (j.contains("boundsConforming")) {
    auto conforming = boundsFrom(j, "boundsConforming");
    if (!conforming) return conforming.error();
    info.boundsConforming = *conforming;
  } else {
    warnings.push_back("ept.json has no 'boundsConforming'; the cube is used instead");
    info.boundsConforming = info.bounds;
  }
  TRAVERSE_TRY(readScalars(j, info, warnings));
  TRAVERSE_TRY(readSchema(j, info, warnings));
  std::string unknown;
  for (const auto& item : j.items()) {
    if (!kTopLevelFields.count(item.key())) unknown += (unknown.empty() ? "" : ", ") + item.key();
  }
  if (!unknown.empty()) warnings.push_back("ept.json: fields not in EPT 1.0.0 are ignored (" + unknown + ")");
  return info;
}

std::string eptJsonText(const EptInfo& info) {
  Json j;
  j["bounds"] = boundsJson(info.bounds);
  j["boundsConforming"] = boundsJson(info.boundsConforming);
  j["dataType"] = info.dataType;
  j["hierarchyType"] = info.hierarchyType;
  j["points"] = info.points;
  Json schema = Json::array();
  for (const auto& d : info.schema) {
    Json e = {{"name", d.name}, {"type", typeName(d.type)}, {"size", d.size}};
    if (d.scale != 1.0) e["scale"] = d.scale;
    if (d.offset != 0.0) e["offset"] = d.offset;
    schema.push_back(e);
  }
  j["schema"] = schema;
  j["span"] = info.span;
  Json srs = Json::parse(info.srsJson, nullptr, false);
  j["srs"] = srs.is_object() ? srs : Json::object();
  j["version"] = info.version;
  return j.dump(2) + "\n";
}

Result<Hierarchy> parseHierarchyJson(const std::string& text) {
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Error::format("hierarchy is not a JSON object");
  Hierarchy h;
  for (const auto& item : j.items()) {
    auto key = EptKey::parse(item.key());
    if (!key) return Error::format("hierarchy: " + key.error().message);
    if (!item.value().is_number_integer() || item.value().get<std::int64_t>() < -1) {
      return Error::format("hierarchy: node " + item.key() +
                           " must map to a point count or -1, not " +
                           item.value().dump(-1, ' ', false, Json::error_handler_t::replace).substr(0, 40));
    }
    h[*key] = item.value().get<std::int64_t>();
  }
  return h;
}

std::string hierarchyJsonText(const Hierarchy& hierarchy) {
  Json j = Json::object();
  for (const auto& [key, count] : hierarchy) j[key.name()] = count;
  return j.dump() + "\n";
}

namespace {

double readValue(const EptDimension& d, const std::uint8_t* p) {
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof v);  // tiles are little-endian, as is every target of Traverse
    return static_cast<double>(v);
  };
  switch (d.type) {
    case DimType::Float: return d.size == 4 ? load(float{}) : load(double{});
    case DimType::Signed:
      switch (d.size) {
        case 1: return load(std::int8_t{});
        case 2: return load(std::int16_t{});
        case 4: return load(std::int32_t{});
        default: return load(std::int64_t{});
      }
    case DimType::Unsigned:
      switch (d.size) {
        case 1: return load(std::uint8_t{});
        case 2: return load(std::uint16_t{});
        case 4: return load(std::uint32_t{});
        default: return load(std::uint64_t{});
      }
  }
  return 0.0;
}

// A finite value clamped to [lo, hi]; NaN becomes lo (damaged tiles must not reach a cast).
double clampFinite(double v, double lo, double hi) {
  return std::isfinite(v) ? std::clamp(v, lo, hi) : (v > 0 ? hi : lo);
}

struct Column {
  int dim = -1;
  std::size_t offset = 0;
};

Column column(const EptInfo& info, const char* name) {
  Column c;
  std::size_t off = 0;
  for (std::size_t i = 0; i < info.schema.size(); ++i) {
    if (info.schema[i].name == name) {
      c.dim = static_cast<int>(i);
      c.offset = off;
    }
    off += static_cast<std::size_t>(info.schema[i].size);
  }
  return c;
}

}  // namespace

std::uint32_t tileFields(const EptInfo& info) {
  std::uint32_t fields = 0;
  if (info.find("Intensity") >= 0) fields |= kIntensity;
  if (info.find("Classification") >= 0) fields |= kLabel;
  if (info.find("GpsTime") >= 0) fields |= kTime;
  if (info.find("Red") >= 0 && info.find("Green") >= 0 && info.find("Blue") >= 0) fields |= kColor;
  return fields;
}

Result<PointCloud> decodeBinaryTile(const EptInfo& info, const std::uint8_t* data,
                                    std::size_t size, std::int64_t expectedPoints,
                                    double timeBase, const std::string& name) {
  const std::size_t stride = info.pointSize();
  if (stride == 0) return Error::format(name + ": the schema has no bytes per point");
  if (expectedPoints >= 0 && static_cast<std::uint64_t>(expectedPoints) * stride != size) {
    return Error::format(name + " holds " + std::to_string(size) + " bytes, not the " +
                         std::to_string(static_cast<std::uint64_t>(expectedPoints) * stride) +
                         " of its " + std::to_string(expectedPoints) + " points (" +
                         (static_cast<std::uint64_t>(expectedPoints) * stride > size ? "truncated"
                                                                                     : "too long") +
                         ")");
  }
  if (size % stride != 0) {
    return Error::format(name + " holds " + std::to_string(size) +
                         " bytes, not a whole number of " + std::to_string(stride) + "-byte points");
  }
  const std::size_t n = size / stride;
  const Column cx = column(info, "X"), cy = column(info, "Y"), cz = column(info, "Z");
  const Column ci = column(info, "Intensity"), cc = column(info, "Classification");
  const Column ct = column(info, "GpsTime");
  const Column cr = column(info, "Red"), cg = column(info, "Green"), cb = column(info, "Blue");
  const bool rgb = cr.dim >= 0 && cg.dim >= 0 && cb.dim >= 0;
  PointCloud cloud;
  cloud.origin = 0.5 * (info.bounds.min + info.bounds.max);
  cloud.resize(n);
  cloud.setFields(tileFields(info));  // a field is present when it has the points' length
  auto value = [&](const Column& c, const std::uint8_t* rec) {
    const EptDimension& d = info.schema[static_cast<std::size_t>(c.dim)];
    return readValue(d, rec + c.offset) * d.scale + d.offset;
  };
  bool wideColor = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* rec = data + i * stride;
    const Eigen::Vector3d w(value(cx, rec), value(cy, rec), value(cz, rec));
    cloud.positions[i] = (w - cloud.origin).cast<float>();
    if (ci.dim >= 0) cloud.intensity[i] = static_cast<float>(value(ci, rec));
    if (cc.dim >= 0) cloud.label[i] = static_cast<std::uint16_t>(clampFinite(value(cc, rec), 0.0, 65535.0));
    if (ct.dim >= 0) cloud.time[i] = static_cast<float>(value(ct, rec) - timeBase);
    if (rgb) wideColor = wideColor || value(cr, rec) > 255 || value(cg, rec) > 255 || value(cb, rec) > 255;
  }
  if (rgb) {
    const int shift = wideColor ? 8 : 0;
    auto channel = [shift](double v) {
      return static_cast<std::uint8_t>(
          static_cast<std::int64_t>(clampFinite(v, 0.0, 65535.0)) >> shift & 0xff);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* rec = data + i * stride;
      cloud.color[i] = {channel(value(cr, rec)), channel(value(cg, rec)), channel(value(cb, rec))};
    }
  }
  return cloud;
}

}  // namespace traverse::octree
