#include "sim/Scene.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "sim/EmbeddedScenes.hpp"
#include "core/TextFile.hpp"

namespace traverse::sim {
namespace {

using nlohmann::json;

constexpr struct {
  SurfaceClass surface;
  const char* name;
} kClassNames[] = {
    {SurfaceClass::Unknown, "unknown"},  {SurfaceClass::Floor, "floor"},
    {SurfaceClass::Ceiling, "ceiling"},  {SurfaceClass::Wall, "wall"},
    {SurfaceClass::Pillar, "pillar"},    {SurfaceClass::Door, "door"},
    {SurfaceClass::Window, "window"},    {SurfaceClass::Glass, "glass"},
    {SurfaceClass::Furniture, "furniture"}, {SurfaceClass::Person, "person"},
};

// Parse failures carry the JSON path of the bad value ("walls[2].openings[0].width").
struct SceneError {
  std::string message;
};

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw SceneError{where + " " + what};
}

double number(const json& j, const char* key, const std::string& where, double fallback) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) fail(where + "." + key, "must be a number");
  return j[key].get<double>();
}

double requiredNumber(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) fail(where, std::string("needs '") + key + "'");
  return number(j, key, where, 0.0);
}

std::string text(const json& j, const char* key, const std::string& fallback = {}) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : fallback;
}

Eigen::Vector2d vec2(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    fail(where, "must be [x, y] in metres");
  }
  return {j[0].get<double>(), j[1].get<double>()};
}

Eigen::Vector3d vec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
      !j[2].is_number()) {
    fail(where, "must be [x, y, z] in metres");
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

SurfaceClass surface(const json& j, const std::string& where, SurfaceClass fallback) {
  if (!j.contains("surface")) return fallback;
  const auto name = text(j, "surface");
  const auto c = surfaceClassFromName(name);
  if (c == SurfaceClass::Unknown) fail(where + ".surface", "is not a surface class: '" + name + "'");
  return c;
}

Opening parseOpening(const json& j, const std::string& where, double wallLength) {
  Opening o;
  const auto kind = text(j, "kind", "entrance");
  if (kind == "entrance") {
    o.kind = Opening::Kind::Entrance;
  } else if (kind == "door") {
    o.kind = Opening::Kind::Door;
  } else if (kind == "window") {
    o.kind = Opening::Kind::Window;
    o.sill = 0.9;
  } else {
    fail(where + ".kind", "must be entrance, door or window, not '" + kind + "'");
  }
  o.start = requiredNumber(j, "start", where);
  o.width = requiredNumber(j, "width", where);
  o.sill = number(j, "sill", where, o.sill);
  o.head = number(j, "head", where, o.head);
  if (o.width <= 0 || o.start < 0 || o.start + o.width > wallLength + 1e-9) {
    fail(where, "does not fit inside its wall");
  }
  if (o.sill < 0 || o.head <= o.sill) fail(where, "needs 0 <= sill < head");
  return o;
}

Wall parseWall(const json& j, const std::string& where) {
  Wall w;
  if (!j.contains("from") || !j.contains("to")) fail(where, "needs 'from' and 'to'");
  w.from = vec2(j["from"], where + ".from");
  w.to = vec2(j["to"], where + ".to");
  w.thickness = number(j, "thickness", where, w.thickness);
  w.surface = surface(j, where, SurfaceClass::Wall);
  const double length = (w.to - w.from).norm();
  if (length < 1e-3) fail(where, "has zero length");
  if (w.thickness <= 0) fail(where + ".thickness", "must be > 0");
  if (j.contains("openings")) {
    const auto& list = j["openings"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      w.openings.push_back(parseOpening(list[i], where + ".openings[" + std::to_string(i) + "]",
                                        length));
    }
  }
  std::sort(w.openings.begin(), w.openings.end(),
            [](const Opening& a, const Opening& b) { return a.start < b.start; });
  for (std::size_t i = 1; i < w.openings.size(); ++i) {
    if (w.openings[i].start < w.openings[i - 1].start + w.openings[i - 1].width) {
      fail(where, "has overlapping openings");
    }
  }
  return w;
}

Block parseBlock(const json& j, const std::string& where) {
  Block b;
  if (!j.contains("min") || !j.contains("max")) fail(where, "needs 'min' and 'max'");
  b.min = vec3(j["min"], where + ".min");
  b.max = vec3(j["max"], where + ".max");
  b.surface = surface(j, where, SurfaceClass::Furniture);
  if ((b.max - b.min).minCoeff() <= 0) fail(where, "needs max > min on every axis");
  return b;
}

Person parsePerson(const json& j, const std::string& where) {
  Person p;
  p.name = text(j, "name", where);
  if (!j.contains("path") || !j["path"].is_array()) fail(where, "needs a 'path' of waypoints");
  for (std::size_t i = 0; i < j["path"].size(); ++i) {
    p.path.push_back(vec2(j["path"][i], where + ".path[" + std::to_string(i) + "]"));
  }
  double length = 0.0;
  for (std::size_t i = 1; i < p.path.size(); ++i) length += (p.path[i] - p.path[i - 1]).norm();
  if (p.path.size() < 2 || length < 0.1) fail(where + ".path", "needs two waypoints 0.1 m apart");
  p.speed = number(j, "speed", where, p.speed);
  p.width = number(j, "width", where, p.width);
  p.depth = number(j, "depth", where, p.depth);
  p.height = number(j, "height", where, p.height);
  p.offset = number(j, "offset", where, p.offset);
  const auto mode = text(j, "mode", "back-and-forth");
  if (mode != "loop" && mode != "back-and-forth") {
    fail(where + ".mode", "must be loop or back-and-forth, not '" + mode + "'");
  }
  p.loop = mode == "loop";
  if (!(p.speed >= 0) || p.speed > 5) fail(where + ".speed", "must be in [0, 5] m/s");
  if (!(p.width > 0) || !(p.depth > 0) || !(p.height > 0)) {
    fail(where, "needs width, depth and height > 0");
  }
  return p;
}

TruthDimension parseTruth(const json& j, const std::string& where) {
  TruthDimension t;
  t.name = text(j, "name");
  if (t.name.empty()) fail(where, "needs a 'name'");
  t.value = requiredNumber(j, "value", where);
  t.height = number(j, "height", where, t.height);
  if (!j.contains("at")) fail(where, "needs 'at'");
  t.at = vec2(j["at"], where + ".at");
  t.source = text(j, "source");
  t.epoch = static_cast<int>(number(j, "epoch", where, 1));
  const json& axis = j.contains("axis") ? j["axis"] : json("x");
  if (axis.is_string()) {
    const auto a = axis.get<std::string>();
    if (a == "x") t.axis = Eigen::Vector3d::UnitX();
    else if (a == "y") t.axis = Eigen::Vector3d::UnitY();
    else if (a == "z") t.axis = Eigen::Vector3d::UnitZ();
    else fail(where + ".axis", "must be x, y, z or [dx, dy, dz]");
  } else {
    t.axis = vec3(axis, where + ".axis");
    if (t.axis.norm() < 1e-9) fail(where + ".axis", "must not be zero");
    t.axis.normalize();
  }
  if (t.value <= 0) fail(where + ".value", "must be > 0");
  return t;
}

template <class T, class F>
std::vector<T> parseList(const json& j, const char* key, F parse) {
  std::vector<T> out;
  if (!j.contains(key)) return out;
  if (!j[key].is_array()) fail(key, "must be a list");
  for (std::size_t i = 0; i < j[key].size(); ++i) {
    out.push_back(parse(j[key][i], std::string(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

SceneChange parseChange(const json& j, const std::string& where, int epoch) {
  SceneChange c;
  c.epoch = epoch;
  c.name = text(j, "name");
  c.objectClass = text(j, "class");
  if (c.name.empty() || c.objectClass.empty()) fail(where, "needs a 'name' and a 'class'");
  c.walls = parseList<Wall>(j, "walls", parseWall);
  c.blocks = parseList<Block>(j, "blocks", parseBlock);
  if (j.contains("open")) {
    if (!j["open"].is_array()) fail(where + ".open", "must be a list");
    for (const auto& o : j["open"]) {
      const double w = number(o, "wall", where + ".open", -1), k = number(o, "opening", where, -1);
      if (w < 0 || k < 0) fail(where + ".open", "needs 'wall' and 'opening' indices");
      c.opens.emplace_back(static_cast<std::size_t>(w), static_cast<std::size_t>(k));
    }
  }
  if (j.contains("box")) {
    c.box.extend(vec3(j["box"].value("min", json()), where + ".box.min"));
    c.box.extend(vec3(j["box"].value("max", json()), where + ".box.max"));
  }
  const bool adds = !c.walls.empty() || !c.blocks.empty();
  if (adds == c.removes()) fail(where, "must either add walls or blocks, or open doors");
  return c;
}

// "epochs": [{"epoch": 2, "path": [...], "changes": [...]}, ...]
void parseEpochs(const json& j, Scene& s) {
  if (!j.contains("epochs")) return;
  if (!j["epochs"].is_array()) fail("epochs", "must be a list");
  for (std::size_t i = 0; i < j["epochs"].size(); ++i) {
    const auto& e = j["epochs"][i];
    const std::string where = "epochs[" + std::to_string(i) + "]";
    const int epoch = static_cast<int>(requiredNumber(e, "epoch", where));
    if (epoch != s.epochCount + 1) fail(where + ".epoch", "must count up from 2");
    s.epochCount = epoch;
    if (e.contains("path")) {
      EpochPath p{epoch, parseList<Eigen::Vector2d>(e, "path", vec2)};
      if (p.path.size() < 2) fail(where + ".path", "needs at least two points");
      s.epochPaths.push_back(p);
    }
    const auto& list = e.contains("changes") ? e["changes"] : json::array();
    for (std::size_t k = 0; k < list.size(); ++k) {
      s.changes.push_back(parseChange(list[k], where + ".changes[" + std::to_string(k) + "]",
                                      epoch));
      for (const auto& [wall, opening] : s.changes.back().opens) {
        if (wall >= s.walls.size() || opening >= s.walls[wall].openings.size() ||
            s.walls[wall].openings[opening].kind != Opening::Kind::Door) {
          fail(where + ".changes[" + std::to_string(k) + "].open", "must name a door opening");
        }
      }
    }
  }
  for (const auto& t : s.truth) {
    if (t.epoch < 1 || t.epoch > s.epochCount) fail("truth '" + t.name + "'", "has no such epoch");
  }
}

ScenePath parsePath(const json& j) {
  ScenePath p;
  p.path = parseList<Eigen::Vector2d>(j, "path", vec2);
  if (p.path.size() < 2) fail("path", "needs at least two points");
  if (j.contains("stations")) {
    if (!j["stations"].is_array()) fail("stations", "must be a list of path vertex indices");
    for (const auto& v : j["stations"]) {
      if (!v.is_number_unsigned() || v.get<std::size_t>() >= p.path.size()) {
        fail("stations", "must list indices of path vertices");
      }
      p.stations.push_back(v.get<std::size_t>());
    }
  }
  return p;
}

Scene parseSceneJson(const json& j) {
  if (!j.is_object()) fail("the document", "must be a JSON object");
  Scene s;
  s.name = text(j, "name");
  if (s.name.empty()) fail("the scene", "needs a 'name'");
  s.description = text(j, "description");
  s.source = text(j, "source");
  if (j.contains("rigs") && j["rigs"].is_array()) {
    for (const auto& r : j["rigs"]) {
      if (r.is_string()) s.rigs.push_back(r.get<std::string>());
    }
  }
  if (s.rigs.empty()) s.rigs.push_back("backpack-vlp16");
  s.floorZ = number(j, "floorZ", "scene", s.floorZ);
  s.ceilingHeight = number(j, "ceilingHeight", "scene", s.ceilingHeight);
  s.slabThickness = number(j, "slabThickness", "scene", s.slabThickness);
  if (s.ceilingHeight <= 0.5) fail("ceilingHeight", "must be more than 0.5 m");
  if (s.slabThickness <= 0) fail("slabThickness", "must be > 0");
  s.walls = parseList<Wall>(j, "walls", parseWall);
  s.blocks = parseList<Block>(j, "blocks", parseBlock);
  s.truth = parseList<TruthDimension>(j, "truth", parseTruth);
  s.people = parseList<Person>(j, "people", parsePerson);
  if (s.walls.empty()) fail("walls", "must list at least one wall");
  auto walk = parsePath(j);
  s.path = std::move(walk.path);
  s.stations = std::move(walk.stations);
  parseEpochs(j, s);
  return s;
}

}  // namespace

const char* surfaceClassName(SurfaceClass c) {
  for (const auto& entry : kClassNames) {
    if (entry.surface == c) return entry.name;
  }
  return "unknown";
}

SurfaceClass surfaceClassFromName(const std::string& name) {
  for (const auto& entry : kClassNames) {
    if (name == entry.name) return entry.surface;
  }
  return SurfaceClass::Unknown;
}

Eigen::AlignedBox2d Scene::footprint() const {
  Eigen::AlignedBox2d box;
  for (const auto& w : walls) {
    const Eigen::Vector2d pad = Eigen::Vector2d::Constant(w.thickness / 2);
    box.extend(w.from - pad).extend(w.from + pad).extend(w.to - pad).extend(w.to + pad);
  }
  return box;
}

Result<Scene> sceneAtEpoch(const Scene& scene, int epoch) {
  if (epoch < 1 || epoch > scene.epochCount) {
    return Error::invalid("scene '" + scene.name + "' has " +
                          (scene.epochCount == 1 ? std::string("one epoch")
                                                 : std::to_string(scene.epochCount) + " epochs") +
                          ", not epoch " + std::to_string(epoch));
  }
  Scene out = scene;
  out.epoch = epoch;
  for (const auto& c : scene.changes) {
    if (c.epoch > epoch) continue;
    out.walls.insert(out.walls.end(), c.walls.begin(), c.walls.end());
    out.blocks.insert(out.blocks.end(), c.blocks.begin(), c.blocks.end());
    for (const auto& [wall, opening] : c.opens) {
      out.walls[wall].openings[opening].kind = Opening::Kind::Entrance;
    }
  }
  for (const auto& p : scene.epochPaths) {
    if (p.epoch <= epoch) out.path = p.path;
  }
  out.truth.clear();
  for (const auto& t : scene.truth) {
    if (t.epoch <= epoch) out.truth.push_back(t);
  }
  return out;
}

Eigen::AlignedBox3d changeBox(const Scene& scene, const SceneChange& c) {
  if (!c.box.isEmpty()) return c.box;
  Eigen::AlignedBox3d box;
  const double z0 = scene.floorZ, z1 = scene.floorZ + scene.ceilingHeight;
  for (const auto& w : c.walls) {
    const Eigen::Vector2d u = (w.to - w.from).normalized(), n(-u.y(), u.x());
    for (const Eigen::Vector2d& end : {w.from, w.to}) {
      for (const double side : {-0.5, 0.5}) {
        const Eigen::Vector2d p = end + n * (side * w.thickness);
        box.extend(Eigen::Vector3d(p.x(), p.y(), z0)).extend(Eigen::Vector3d(p.x(), p.y(), z1));
      }
    }
  }
  for (const auto& b : c.blocks) box.extend(b.min).extend(b.max);
  for (const auto& [wall, opening] : c.opens) {  // the leaf as SceneMesh builds it
    const Wall& w = scene.walls[wall];
    const Opening& o = w.openings[opening];
    const Eigen::Vector2d u = (w.to - w.from).normalized(), n(-u.y(), u.x());
    const Eigen::Vector2d face = w.from - n * (w.thickness / 2);
    for (const double s : {o.start, o.start + o.width}) {
      for (const double d : {0.01, 0.05}) {
        const Eigen::Vector2d p = face + u * s + n * d;
        box.extend(Eigen::Vector3d(p.x(), p.y(), z0 + o.sill));
        box.extend(Eigen::Vector3d(p.x(), p.y(), z0 + std::min(o.head, scene.ceilingHeight)));
      }
    }
  }
  return box;
}

Result<Scene> parseScene(const std::string& text, const std::string& where) {
  try {
    return parseSceneJson(json::parse(text));
  } catch (const SceneError& e) {
    return Error::format(where + ": " + e.message);
  } catch (const json::exception& e) {
    return Error::format(where + ": not valid scene JSON (" + std::string(e.what()) + ")");
  }
}

Result<ScenePath> loadScenePath(const std::string& nameOrPath) {
  const bool isFile = nameOrPath.size() > 5 &&
                      nameOrPath.compare(nameOrPath.size() - 5, 5, ".json") == 0;
  if (!isFile) {
    auto scene = loadScene(nameOrPath);
    if (!scene) return scene.error();
    return ScenePath{scene->path, scene->stations};
  }
  const auto text = readTextFile(nameOrPath);
  if (!text) return Error::io("cannot open path file '" + nameOrPath + "'");
  try {
    const json j = json::parse(*text);
    if (!j.is_object()) fail("the document", "must be a JSON object");
    return parsePath(j);
  } catch (const SceneError& e) {
    return Error::format(nameOrPath + ": " + e.message);
  } catch (const json::exception& e) {
    return Error::format(nameOrPath + ": not valid path JSON (" + std::string(e.what()) + ")");
  }
}

std::vector<SceneSummary> builtinScenes() {
  std::vector<SceneSummary> out;
  for (const auto& e : detail::embeddedScenes()) {
    auto scene = parseScene(e.json, std::string(e.name) + ".json");
    if (!scene) continue;  // a broken built-in fails SceneTest, never the user
    out.push_back({scene->name, scene->description, scene->rigs});
  }
  return out;
}

Result<Scene> loadScene(const std::string& nameOrPath) {
  const bool isFile = nameOrPath.size() > 5 &&
                      nameOrPath.compare(nameOrPath.size() - 5, 5, ".json") == 0;
  if (isFile) {
    const auto text = readTextFile(nameOrPath);
    if (!text) return Error::io("cannot open scene file '" + nameOrPath + "'");
    return parseScene(*text, nameOrPath);
  }
  std::string names;
  for (const auto& e : detail::embeddedScenes()) {
    if (nameOrPath == e.name) return parseScene(e.json, nameOrPath + ".json");
    names += (names.empty() ? "" : ", ") + std::string(e.name);
  }
  return Error::invalid("no built-in scene '" + nameOrPath + "' (built-in: " + names +
                        "; or give a .json scene file)");
}

}  // namespace traverse::sim
