#include "bim/PlanJson.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/TextFile.hpp"

namespace traverse::bim {
namespace {

using nlohmann::json;

json xy(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

json polygon(const std::vector<Eigen::Vector2d>& poly) {
  json a = json::array();
  for (const auto& p : poly) a.push_back(xy(p));
  return a;
}

Eigen::Vector2d readXy(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

std::vector<Eigen::Vector2d> readPolygon(const json& j) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : j) out.push_back(readXy(p));
  return out;
}

Opening::Kind kindOf(const std::string& k) {
  if (k == "door") return Opening::Kind::Door;
  if (k == "window") return Opening::Kind::Window;
  if (k == "passage") return Opening::Kind::Passage;
  throw std::invalid_argument("opening kind '" + k + "' is not door, window or passage");
}

}  // namespace

std::string planToJson(const FloorPlan& plan) {
  json storeys = json::array(), walls = json::array(), rooms = json::array(),
       columns = json::array();
  for (const auto& s : plan.storeys) {
    storeys.push_back({{"name", s.name}, {"floor", s.floor}, {"ceiling", s.ceiling},
                       {"height", s.height()}});
  }
  for (const auto& w : plan.walls) {
    json openings = json::array();
    for (const auto& o : w.openings) {
      openings.push_back({{"kind", openingKindName(o.kind)}, {"offset", o.offset},
                          {"width", o.width}, {"height", o.height}, {"sill", o.sill}});
    }
    walls.push_back({{"start", xy(w.start)}, {"end", xy(w.end)}, {"thickness", w.thickness},
                     {"thicknessAssumed", w.thicknessAssumed}, {"height", w.height},
                     {"length", w.length()}, {"openings", openings}});
  }
  for (const auto& r : plan.rooms) {
    rooms.push_back({{"name", r.name}, {"polygon", polygon(r.polygon)}, {"area", r.area},
                     {"perimeter", r.perimeter}, {"height", r.height}});
  }
  for (const auto& c : plan.columns) {
    columns.push_back({{"polygon", polygon(c.polygon)}, {"height", c.height}});
  }
  json j = {{"format", "traverse-plan"}, {"version", 1},      {"units", "m"},
            {"storeys", storeys},        {"walls", walls},    {"rooms", rooms},
            {"columns", columns},        {"warnings", plan.warnings}};
  return j.dump(1) + "\n";
}

Result<FloorPlan> planFromJson(const std::string& text, const std::string& where) {
  FloorPlan plan;
  try {
    const json j = json::parse(text);
    for (const auto& s : j.at("storeys")) {
      Storey st;
      st.name = s.value("name", st.name);
      st.floor = s.at("floor").get<double>();
      st.ceiling = s.at("ceiling").get<double>();
      plan.storeys.push_back(st);
    }
    for (const auto& w : j.at("walls")) {
      Wall wall;
      wall.start = readXy(w.at("start"));
      wall.end = readXy(w.at("end"));
      wall.thickness = w.at("thickness").get<double>();
      wall.thicknessAssumed = w.value("thicknessAssumed", false);
      wall.height = w.at("height").get<double>();
      for (const auto& o : w.value("openings", json::array())) {
        Opening op;
        op.kind = kindOf(o.at("kind").get<std::string>());
        op.offset = o.at("offset").get<double>();
        op.width = o.at("width").get<double>();
        op.height = o.at("height").get<double>();
        op.sill = o.value("sill", 0.0);
        wall.openings.push_back(op);
      }
      if (!(wall.thickness > 0) || !(wall.height > 0) || wall.length() <= 0) {
        return Error::format(where + ": a wall needs a length, a thickness and a height above 0");
      }
      plan.walls.push_back(std::move(wall));
    }
    for (const auto& r : j.value("rooms", json::array())) {
      Room room;
      room.name = r.value("name", "");
      room.polygon = readPolygon(r.at("polygon"));
      room.area = r.at("area").get<double>();
      room.perimeter = r.at("perimeter").get<double>();
      room.height = r.at("height").get<double>();
      plan.rooms.push_back(std::move(room));
    }
    for (const auto& c : j.value("columns", json::array())) {
      Column col;
      col.polygon = readPolygon(c.at("polygon"));
      col.height = c.at("height").get<double>();
      plan.columns.push_back(std::move(col));
    }
    for (const auto& w : j.value("warnings", json::array())) plan.warnings.push_back(w.get<std::string>());
  } catch (const std::exception& e) {
    return Error::format(where + ": is not a floor plan (" + e.what() + ")");
  }
  if (plan.storeys.empty()) return Error::format(where + ": has no storey");
  return plan;
}

Result<FloorPlan> readPlanFile(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return text.error();
  return planFromJson(*text, path);
}

}  // namespace traverse::bim
