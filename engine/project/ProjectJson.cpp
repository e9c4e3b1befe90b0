// project.json: the text form of a Project.
//
// {"format": "traverse-project", "version": 1, "name": "...",
//  "recordings": [{"path", "kind"}], "runs": [{"kind", "name", "resultFolder", "parameters",
//  "report"}], "measurements": {MeasurementList JSON}, "exports": [{"path", "kind"}],
//  "view": {"colourMode", "pointSize", "eyeDomeLighting", "clipAbove"?, "camera"?}}
#include <nlohmann/json.hpp>
#include <string>

#include "project/Project.hpp"

namespace traverse::project {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json viewJson(const ViewState& v) {
  json j = {{"colourMode", v.colourMode},
            {"pointSize", v.pointSize},
            {"eyeDomeLighting", v.eyeDomeLighting}};
  if (v.clipAbove) j["clipAbove"] = *v.clipAbove;
  if (v.camera) {
    const Camera& c = *v.camera;
    j["camera"] = {{"position", vec(c.position)},     {"focalPoint", vec(c.focalPoint)},
                   {"viewUp", vec(c.viewUp)},         {"viewAngle", c.viewAngle},
                   {"parallel", c.parallel},          {"parallelScale", c.parallelScale}};
  }
  return j;
}

json objectOrEmpty(const std::string& text) {
  json j = json::parse(text.empty() ? std::string("{}") : text, nullptr, false);
  return j.is_discarded() ? json::object() : j;
}

// Typed reading with one-sentence errors naming the file and the place.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  Error bad(const std::string& where, const std::string& what) const {
    return Error::format(source_ + ": " + where + " " + what);
  }
  Result<std::string> string(const json& o, const char* key, const std::string& where,
                             bool required = false) const {
    auto it = o.find(key);
    if (it == o.end()) {
      if (required) return bad(where, std::string("has no '") + key + "'");
      return std::string();
    }
    if (!it->is_string()) return bad(where, std::string("'") + key + "' is not text");
    return it->get<std::string>();
  }
  Result<double> number(const json& o, const char* key, const std::string& where,
                        double fallback) const {
    auto it = o.find(key);
    if (it == o.end()) return fallback;
    if (!it->is_number()) return bad(where, std::string("'") + key + "' is not a number");
    return it->get<double>();
  }
  Result<bool> boolean(const json& o, const char* key, const std::string& where,
                       bool fallback) const {
    auto it = o.find(key);
    if (it == o.end()) return fallback;
    if (!it->is_boolean()) return bad(where, std::string("'") + key + "' is not true or false");
    return it->get<bool>();
  }
  Result<Eigen::Vector3d> vector(const json& o, const char* key, const std::string& where) const {
    auto it = o.find(key);
    if (it == o.end() || !it->is_array() || it->size() != 3 || !(*it)[0].is_number() ||
        !(*it)[1].is_number() || !(*it)[2].is_number()) {
      return bad(where, std::string("'") + key + "' is not [x, y, z]");
    }
    return Eigen::Vector3d((*it)[0].get<double>(), (*it)[1].get<double>(),
                           (*it)[2].get<double>());
  }
  Result<const json*> array(const json& o, const char* key) const {
    static const json empty = json::array();
    auto it = o.find(key);
    if (it == o.end()) return &empty;
    if (!it->is_array()) return bad(std::string("'") + key + "'", "is not a list");
    return &*it;
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

Result<Camera> readCamera(const json& j, const Reader& r) {
  const std::string where = "view.camera";
  if (!j.is_object()) return r.bad(where, "is not an object");
  Camera c;
  auto position = r.vector(j, "position", where);
  if (!position) return position.error();
  auto focal = r.vector(j, "focalPoint", where);
  if (!focal) return focal.error();
  auto up = r.vector(j, "viewUp", where);
  if (!up) return up.error();
  auto angle = r.number(j, "viewAngle", where, c.viewAngle);
  if (!angle) return angle.error();
  auto parallel = r.boolean(j, "parallel", where, c.parallel);
  if (!parallel) return parallel.error();
  auto scale = r.number(j, "parallelScale", where, c.parallelScale);
  if (!scale) return scale.error();
  c.position = *position;
  c.focalPoint = *focal;
  c.viewUp = *up;
  c.viewAngle = *angle;
  c.parallel = *parallel;
  c.parallelScale = *scale;
  return c;
}

Result<ViewState> readView(const json& root, const Reader& r) {
  ViewState v;
  auto it = root.find("view");
  if (it == root.end()) return v;
  const json& j = *it;
  if (!j.is_object()) return r.bad("'view'", "is not an object");
  auto mode = r.string(j, "colourMode", "view");
  if (!mode) return mode.error();
  if (!mode->empty()) v.colourMode = *mode;
  auto size = r.number(j, "pointSize", "view", v.pointSize);
  if (!size) return size.error();
  v.pointSize = *size;
  auto edl = r.boolean(j, "eyeDomeLighting", "view", v.eyeDomeLighting);
  if (!edl) return edl.error();
  v.eyeDomeLighting = *edl;
  if (j.contains("clipAbove")) {
    auto clip = r.number(j, "clipAbove", "view", 0.0);
    if (!clip) return clip.error();
    v.clipAbove = *clip;
  }
  if (auto c = j.find("camera"); c != j.end()) {
    auto camera = readCamera(*c, r);
    if (!camera) return camera.error();
    v.camera = *camera;
  }
  return v;
}

// An entry {"path", "kind"} of a list (recordings, exports).
Result<std::pair<std::string, std::string>> readPathEntry(const json& e, const std::string& where,
                                                          const std::string& folder,
                                                          const Reader& r) {
  if (!e.is_object()) return r.bad(where, "is not an object");
  auto path = r.string(e, "path", where, true);
  if (!path) return path.error();
  if (path->empty()) return r.bad(where, "has an empty 'path'");
  auto kind = r.string(e, "kind", where);
  if (!kind) return kind.error();
  return std::pair{resolveInFolder(*path, folder), *kind};
}

Result<ProcessingRun> readRun(const json& e, const std::string& where, const std::string& folder,
                              const Reader& r) {
  if (!e.is_object()) return r.bad(where, "is not an object");
  ProcessingRun run;
  auto kind = r.string(e, "kind", where);
  if (!kind) return kind.error();
  if (!kind->empty()) run.kind = *kind;
  auto name = r.string(e, "name", where);
  if (!name) return name.error();
  run.name = *name;
  auto result = r.string(e, "resultFolder", where, true);
  if (!result) return result.error();
  run.resultFolder = resolveInFolder(*result, folder);
  for (auto [key, out] : {std::pair{"parameters", &run.parametersJson},
                          std::pair{"report", &run.reportJson}}) {
    auto it = e.find(key);
    if (it != e.end() && !it->is_object()) {
      return r.bad(where, std::string("'") + key + "' is not an object");
    }
    *out = it == e.end() ? std::string("{}") : it->dump();
  }
  return run;
}

Status readLists(const json& root, const std::string& folder, const Reader& r, Project& p) {
  auto recordings = r.array(root, "recordings");
  if (!recordings) return recordings.error();
  for (std::size_t i = 0; i < (*recordings)->size(); ++i) {
    auto e = readPathEntry((**recordings)[i], "recording " + std::to_string(i + 1), folder, r);
    if (!e) return e.error();
    p.recordings.push_back({e->first, e->second});
  }
  auto runs = r.array(root, "runs");
  if (!runs) return runs.error();
  for (std::size_t i = 0; i < (*runs)->size(); ++i) {
    auto run = readRun((**runs)[i], "run " + std::to_string(i + 1), folder, r);
    if (!run) return run.error();
    p.runs.push_back(std::move(*run));
  }
  auto exports = r.array(root, "exports");
  if (!exports) return exports.error();
  for (std::size_t i = 0; i < (*exports)->size(); ++i) {
    auto e = readPathEntry((**exports)[i], "export " + std::to_string(i + 1), folder, r);
    if (!e) return e.error();
    p.exports.push_back({e->first, e->second});
  }
  return {};
}

}  // namespace

std::string toJson(const Project& p, const std::string& folder) {
  json recordings = json::array();
  for (const Recording& rec : p.recordings) {
    recordings.push_back({{"path", relativeToFolder(rec.path, folder)}, {"kind", rec.kind}});
  }
  json runs = json::array();
  for (const ProcessingRun& run : p.runs) {
    runs.push_back({{"kind", run.kind},
                    {"name", run.name},
                    {"resultFolder", relativeToFolder(run.resultFolder, folder)},
                    {"parameters", objectOrEmpty(run.parametersJson)},
                    {"report", objectOrEmpty(run.reportJson)}});
  }
  json exports = json::array();
  for (const ExportRecord& e : p.exports) {
    exports.push_back({{"path", relativeToFolder(e.path, folder)}, {"kind", e.kind}});
  }
  const json j = {{"format", "traverse-project"},
                  {"version", kFormatVersion},
                  {"name", p.name},
                  {"recordings", recordings},
                  {"runs", runs},
                  {"measurements", json::parse(p.measurements.toJson())},
                  {"exports", exports},
                  {"view", viewJson(p.view)}};
  return j.dump(2) + "\n";
}

Result<Project> projectFromJson(const std::string& text, const std::string& folder,
                                const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    return Error::format(source + ": is not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  const Reader r(source);
  if (!root.is_object()) return Error::format(source + ": is not a JSON object");
  auto format = root.find("format");
  if (format == root.end() || *format != "traverse-project") {
    return Error::format(source + ": is not a Traverse project file (no \"format\": "
                                  "\"traverse-project\")");
  }
  auto version = root.find("version");
  if (version == root.end() || !version->is_number_integer() || version->get<int>() < 1) {
    return Error::format(source + ": has no valid format 'version'");
  }
  if (version->get<int>() > kFormatVersion) {
    return Error::unsupported(source + ": was written by a newer Traverse (project format " +
                              std::to_string(version->get<int>()) + "; this one reads up to " +
                              std::to_string(kFormatVersion) + ")");
  }
  Project p;
  auto name = r.string(root, "name", "the project");
  if (!name) return name.error();
  p.name = *name;
  TRAVERSE_TRY(readLists(root, folder, r, p));
  if (auto m = root.find("measurements"); m != root.end()) {
    auto list = measure::MeasurementList::fromJson(m->dump(), source);
    if (!list) return list.error();
    p.measurements = std::move(*list);
  }
  auto view = readView(root, r);
  if (!view) return view.error();
  p.view = *view;
  return p;
}

}  // namespace traverse::project
