#include "measure/SectionExport.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_set>

#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"
#include "measure/Grid2d.hpp"

namespace traverse::measure {
namespace {

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  return ext;
}

// Indices of the points drawn: all, or the first of each cell.
std::vector<std::size_t> drawnPoints(const Section& section, double cell) {
  std::vector<std::size_t> kept;
  std::unordered_set<std::int64_t> seen;
  for (std::size_t i = 0; i < section.points.size(); ++i) {
    const auto& p = section.points[i];
    if (cell > 0) {
      const auto key = internal::cellKey(static_cast<std::int64_t>(std::floor(p.x() / cell)),
                                         static_cast<std::int64_t>(std::floor(p.y() / cell)));
      if (!seen.insert(key).second) continue;
    }
    kept.push_back(i);
  }
  return kept;
}

Status writeText(const std::string& path, const std::string& text) {
  return writeFileAtomically(path, text);
}

struct Box {
  Eigen::Vector2d min = Eigen::Vector2d::Constant(1e300), max = Eigen::Vector2d::Constant(-1e300);
  void add(const Eigen::Vector2d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

// The largest 1-2-5 length not above a fifth of the drawing's width.
double scaleBarLength(double width) {
  double best = 0.1;
  for (double decade = 0.1; decade <= 1e4; decade *= 10) {
    for (double f : {1.0, 2.0, 5.0}) {
      if (f * decade <= std::max(width / 5.0, 0.1)) best = f * decade;
    }
  }
  return best;
}

void svgScaleBar(std::ostream& s, const Box& box, double margin, double radius) {
  const double width = box.max.x() - box.min.x();
  const double len = scaleBarLength(width);
  const double y = box.max.y() - box.min.y() + margin * 1.5;
  s << "  <g id=\"scale-bar\" stroke=\"black\" stroke-width=\"" << radius * 2 << "\">\n"
    << "    <line x1=\"" << margin << "\" y1=\"" << y << "\" x2=\"" << margin + len << "\" y2=\""
    << y << "\"/>\n"
    << "    <text x=\"" << margin << "\" y=\"" << y - margin * 0.2 << "\" font-size=\""
    << margin * 0.4 << "\" stroke=\"none\">" << len << " m</text>\n  </g>\n";
}

}  // namespace

SectionFormat sectionFormatFromExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == "svg") return SectionFormat::Svg;
  if (ext == "dxf") return SectionFormat::Dxf;
  if (ext == "ply") return SectionFormat::Ply;
  return SectionFormat::Unknown;
}

Result<DrawingSummary> writeSectionSvg(const std::string& path, const Section& section,
                                       const std::vector<WallLine>& walls,
                                       const DrawingOptions& options) {
  const auto kept = drawnPoints(section, options.cell);
  Box box;
  for (std::size_t i : kept) box.add(section.points[i]);
  for (const auto& w : walls) {
    box.add(w.from);
    box.add(w.to);
  }
  if (box.min.x() > box.max.x()) box.add(Eigen::Vector2d::Zero());
  const double margin = 0.5;
  const Eigen::Vector2d size = box.max - box.min + Eigen::Vector2d::Constant(2 * margin);
  const double pageH = size.y() + margin * 2;  // room for the scale bar below
  // Section (u, v) -> SVG (x, y): shifted into the margin, v mirrored so up stays up.
  const auto X = [&](const Eigen::Vector2d& p) { return p.x() - box.min.x() + margin; };
  const auto Y = [&](const Eigen::Vector2d& p) { return box.max.y() - p.y() + margin; };
  std::ostringstream s;
  s << std::fixed << std::setprecision(4);
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\""
    << size.x() * 1000 / options.scale << "mm\" height=\"" << pageH * 1000 / options.scale
    << "mm\" viewBox=\"0 0 " << size.x() << ' ' << pageH << "\">\n"
    << "  <title>" << (section.kind == SectionKind::Horizontal ? "horizontal" : "vertical")
    << " section, 1 unit = 1 m, drawn at 1:" << options.scale << "</title>\n"
    << "  <g id=\"points\" fill=\"#333333\" stroke=\"none\">\n";
  for (std::size_t i : kept) {
    s << "    <circle cx=\"" << X(section.points[i]) << "\" cy=\"" << Y(section.points[i])
      << "\" r=\"" << options.pointRadius << "\"/>\n";
  }
  s << "  </g>\n  <g id=\"walls\" stroke=\"#d62728\" stroke-width=\"" << options.pointRadius * 2
    << "\">\n";
  for (const auto& w : walls) {
    s << "    <line x1=\"" << X(w.from) << "\" y1=\"" << Y(w.from) << "\" x2=\"" << X(w.to)
      << "\" y2=\"" << Y(w.to) << "\"/>\n";
  }
  s << "  </g>\n";
  svgScaleBar(s, box, margin, options.pointRadius);
  s << "</svg>\n";
  TRAVERSE_TRY(writeText(path, s.str()));
  return DrawingSummary{kept.size(), walls.size()};
}

Result<DrawingSummary> writeSectionDxf(const std::string& path, const Section& section,
                                       const std::vector<WallLine>& walls,
                                       const DrawingOptions& options) {
  const auto kept = drawnPoints(section, options.cell);
  const double z = section.kind == SectionKind::Horizontal ? section.z : 0.0;
  std::ostringstream s;
  s << std::fixed << std::setprecision(4);
  const auto pair = [&s](int code, const auto& value) { s << code << '\n' << value << '\n'; };
  pair(0, "SECTION"); pair(2, "HEADER"); pair(9, "$ACADVER"); pair(1, "AC1009");
  pair(0, "ENDSEC");
  pair(0, "SECTION"); pair(2, "TABLES");
  pair(0, "TABLE"); pair(2, "LTYPE"); pair(70, 1);
  pair(0, "LTYPE"); pair(2, "CONTINUOUS"); pair(70, 0); pair(3, "Solid line"); pair(72, 65);
  pair(73, 0); pair(40, 0.0);
  pair(0, "ENDTAB");
  pair(0, "TABLE"); pair(2, "LAYER"); pair(70, 1);
  pair(0, "LAYER"); pair(2, "SECTION"); pair(70, 0); pair(62, 7); pair(6, "CONTINUOUS");
  pair(0, "ENDTAB");
  pair(0, "ENDSEC");
  pair(0, "SECTION"); pair(2, "ENTITIES");
  for (std::size_t i : kept) {
    pair(0, "POINT"); pair(8, "SECTION");
    pair(10, section.points[i].x()); pair(20, section.points[i].y()); pair(30, z);
  }
  for (const auto& w : walls) {
    pair(0, "LINE"); pair(8, "SECTION");
    pair(10, w.from.x()); pair(20, w.from.y()); pair(30, z);
    pair(11, w.to.x()); pair(21, w.to.y()); pair(31, z);
  }
  pair(0, "ENDSEC");
  pair(0, "EOF");
  TRAVERSE_TRY(writeText(path, s.str()));
  return DrawingSummary{kept.size(), walls.size()};
}

Result<DrawingSummary> writeSectionPly(const std::string& path, const Section& section) {
  TRAVERSE_TRY(writeCloudFile(path, section.cloud));
  return DrawingSummary{section.cloud.size(), 0};
}

Result<DrawingSummary> writeSection(const std::string& path, const Section& section,
                                    const std::vector<WallLine>& walls,
                                    const DrawingOptions& options) {
  switch (sectionFormatFromExtension(path)) {
    case SectionFormat::Svg: return writeSectionSvg(path, section, walls, options);
    case SectionFormat::Dxf: return writeSectionDxf(path, section, walls, options);
    case SectionFormat::Ply: return writeSectionPly(path, section);
    case SectionFormat::Unknown: break;
  }
  return Error::invalid(path + ": the section format is chosen by the extension: .svg, .dxf or .ply");
}

std::string wallsJson(const Section& section, const std::vector<WallLine>& walls) {
  using nlohmann::json;
  json head;
  if (section.kind == SectionKind::Horizontal) {
    head = {{"kind", "horizontal"}, {"z", section.z}, {"dz", section.dz}};
  } else {
    json line = json::array();
    for (const auto& p : section.polyline) line.push_back({p.x(), p.y()});
    head = {{"kind", "vertical"}, {"polyline", line}, {"halfWidth", section.halfWidth}};
  }
  head["points"] = section.size();
  json list = json::array();
  for (const auto& w : walls) {
    list.push_back({{"from", {w.from.x(), w.from.y()}}, {"to", {w.to.x(), w.to.y()}},
                    {"length", w.length()}, {"direction", {w.direction.x(), w.direction.y()}},
                    {"points", w.pointCount}, {"rms", w.rms}, {"spread", w.spread}});
  }
  return json{{"section", head}, {"walls", list}}.dump(2) + "\n";
}

}  // namespace traverse::measure
