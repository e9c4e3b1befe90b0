// MeasurementList persistence: JSON (project file) and CSV (export).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/AtomicFile.hpp"
#include "measure/Measurements.hpp"
#include "core/TextFile.hpp"

namespace traverse::measure {
namespace {

using nlohmann::json;

Status writeAtomically(const std::string& path, const std::string& text) {
  return writeFileAtomically(path, text);
}

json toJsonItem(const Measurement& m) {
  json points = json::array();
  for (const auto& p : m.points) points.push_back({p.x(), p.y(), p.z()});
  return {{"name", m.name}, {"kind", measurementKindName(m.kind)}, {"points", points},
          {"value", m.value}, {"unit", m.unit}, {"note", m.note}};
}

Result<Measurement> fromJsonItem(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("kind") || !j.contains("points")) {
    return Error::format(where + " needs 'kind' and 'points'");
  }
  auto kind = parseMeasurementKind(j.at("kind").get<std::string>());
  if (!kind) return Error::format(where + ": " + kind.error().message);
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : j.at("points")) {
    if (!p.is_array() || p.size() != 3) return Error::format(where + ": a point is not [x, y, z]");
    points.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  auto m = makeMeasurement(j.value("name", std::string()), *kind, std::move(points),
                           j.value("value", 0.0));
  if (!m) return Error::format(where + ": " + m.error().message);
  // The stored value is what the user saw; computed kinds give the same from their points.
  m->value = j.value("value", m->value);
  m->unit = j.value("unit", std::string("m"));
  m->note = j.value("note", std::string());
  return m;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string MeasurementList::toJson() const {
  json items = json::array();
  for (const auto& m : items_) items.push_back(toJsonItem(m));
  return json{{"version", 1}, {"measurements", items}}.dump(2) + "\n";
}

Result<MeasurementList> MeasurementList::fromJson(const std::string& text,
                                                  const std::string& source) {
  try {
    const json j = json::parse(text);
    if (!j.is_object() || !j.contains("measurements") || !j["measurements"].is_array()) {
      return Error::format(source + ": has no 'measurements' list");
    }
    if (j.value("version", 1) != 1) {
      return Error::unsupported(source + ": measurement list version " +
                                std::to_string(j.value("version", 0)) + " is not supported");
    }
    MeasurementList list;
    std::size_t n = 0;
    for (const auto& item : j["measurements"]) {
      auto m = fromJsonItem(item, source + ": measurement " + std::to_string(++n));
      if (!m) return m.error();
      list.items_.push_back(std::move(*m));
    }
    return list;
  } catch (const json::exception& e) {
    return Error::format(source + ": is not a valid measurement list (" + e.what() + ")");
  }
}

Status MeasurementList::save(const std::string& path) const {
  return writeAtomically(path, toJson());
}

Result<MeasurementList> MeasurementList::load(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return text.error();
  return fromJson(*text, path);
}

std::string MeasurementList::toCsv() const {
  std::size_t maxPoints = 0;
  for (const auto& m : items_) maxPoints = std::max(maxPoints, m.points.size());
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10);
  s << "name,kind,value,unit,points";
  for (std::size_t i = 1; i <= maxPoints; ++i) s << ",x" << i << ",y" << i << ",z" << i;
  s << ",note\n";
  for (const auto& m : items_) {
    s << csvField(m.name) << ',' << measurementKindName(m.kind) << ',' << m.value << ','
      << csvField(m.unit) << ',' << m.points.size();
    for (std::size_t i = 0; i < maxPoints; ++i) {
      if (i < m.points.size()) {
        s << ',' << m.points[i].x() << ',' << m.points[i].y() << ',' << m.points[i].z();
      } else {
        s << ",,,";
      }
    }
    s << ',' << csvField(m.note) << '\n';
  }
  return s.str();
}

Status MeasurementList::exportCsv(const std::string& path) const {
  return writeAtomically(path, toCsv());
}

}  // namespace traverse::measure
