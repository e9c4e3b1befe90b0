// traverse section IN --z 1.5 --dz 0.1 --out FILE.(svg|dxf|ply): a horizontal section (or a
// vertical one along --line), its wall lines, and the drawing.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "measure/Section.hpp"
#include "measure/SectionExport.hpp"
#include "measure/WallLines.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "section";

// "x1,y1,x2,y2[,x3,y3...]" -> the polyline.
bool parseLine(const std::string& text, std::vector<Eigen::Vector2d>& line) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    double x = 0;
    if (!parseNumber(item, x)) return false;
    v.push_back(x);
  }
  if (v.size() < 4 || v.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < v.size(); i += 2) line.emplace_back(v[i], v[i + 1]);
  return true;
}

Result<measure::Section> cut(const Args& args, const PointCloud& cloud, Context& ctx, bool& usage) {
  usage = true;
  if (const auto line = args.value("line")) {
    measure::VerticalSectionSettings vs;
    if (!parseLine(*line, vs.polyline)) {
      return Error::invalid("--line needs x1,y1,x2,y2[,x3,y3...] in metres, not '" + *line + "'");
    }
    if (!numberOption(args, "width", vs.halfWidth, ctx, kName, false)) return Error::invalid("");
    if (auto st = vs.validate(); !st) return st.error();
    usage = false;
    return measure::verticalSection(cloud, vs, ctx.progress);
  }
  measure::HorizontalSectionSettings hs;
  if (!numberOption(args, "z", hs.z, ctx, kName, false) ||
      !numberOption(args, "dz", hs.dz, ctx, kName, false)) {
    return Error::invalid("");
  }
  if (auto st = hs.validate(); !st) return st.error();
  usage = false;
  return measure::horizontalSection(cloud, hs, ctx.progress);
}

Status writeWalls(const std::string& path, const measure::Section& section,
                  const std::vector<measure::WallLine>& walls) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error::io(path + ": cannot be written");
  out << measure::wallsJson(section, walls);
  if (!out.flush()) return Error::io(path + ": writing failed");
  return {};
}

void printSummary(const measure::Section& s, const std::vector<measure::WallLine>& walls,
                  const measure::DrawingSummary& d, const std::string& out, Context& ctx) {
  ctx.out << std::fixed << std::setprecision(3);
  if (s.kind == measure::SectionKind::Horizontal) {
    ctx.out << "horizontal section at z = " << s.z << " +- " << s.dz << " m: ";
  } else {
    ctx.out << "vertical section along " << measure::polylineLength2d(s.polyline) << " m (+- "
            << s.halfWidth << " m): ";
  }
  ctx.out << s.size() << " points, " << walls.size() << " wall lines\n";
  std::size_t shown = 0;
  for (const auto& w : walls) {
    if (++shown > 10) break;
    ctx.out << "  wall " << std::setw(8) << w.length() << " m  (" << w.from.x() << ", "
            << w.from.y() << ") -> (" << w.to.x() << ", " << w.to.y() << ")  " << w.pointCount
            << " points, spread " << w.spread << " m\n";
  }
  if (walls.size() > 10) ctx.out << "  ... " << walls.size() - 10 << " more\n";
  ctx.out << "  wrote " << out << " (" << d.points << " points, " << d.walls << " lines)\n";
}

int runSection(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, kName, "give one cloud file IN", kExitUsage);
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out FILE.svg|dxf|ply", kExitUsage);
  if (measure::sectionFormatFromExtension(*out) == measure::SectionFormat::Unknown) {
    return fail(ctx, kName, *out + ": --out must end in .svg, .dxf or .ply", kExitUsage);
  }
  measure::DrawingOptions drawing;
  if (!numberOption(args, "cell", drawing.cell, ctx, kName, false)) return kExitUsage;
  if (!(drawing.cell >= 0)) return fail(ctx, kName, "--cell must be >= 0", kExitUsage);
  auto cloud = readInputCloud(args.positional().front(), "to cut a section of", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  bool usage = false;
  auto section = cut(args, *cloud, ctx, usage);
  if (!section) {
    if (section.error().message.empty()) return kExitUsage;  // already reported
    return fail(ctx, kName, section.error().message, usage ? kExitUsage : kExitFailed);
  }
  if (section->size() == 0) ctx.err << "traverse section: warning: the section holds no points\n";
  auto walls = measure::extractWallLines(section->points);
  if (!walls) return fail(ctx, kName, walls.error().message);
  auto written = measure::writeSection(*out, *section, *walls, drawing);
  if (!written) return fail(ctx, kName, written.error().message);
  if (const auto wallsPath = args.value("walls")) {
    if (auto st = writeWalls(*wallsPath, *section, *walls); !st) {
      return fail(ctx, kName, st.error().message);
    }
  }
  printSummary(*section, *walls, *written, *out, ctx);
  return kExitOk;
}

}  // namespace

std::vector<Command> sectionCommands() {
  Command c;
  c.name = kName;
  c.summary = "cut a horizontal or vertical section and draw it (SVG, DXF, PLY)";
  c.help =
      "Usage: traverse section IN --out FILE.(svg|dxf|ply) [--z Z] [--dz DZ]\n"
      "                        [--line X1,Y1,X2,Y2[,...] [--width W]] [--walls walls.json]\n"
      "                        [--cell C]\n\n"
      "Cuts the cloud IN (any cloud file 'traverse info' reads) and writes the section:\n"
      "a horizontal slice z in [Z - DZ, Z + DZ] drawn in world (x, y), or with --line a\n"
      "vertical section along the polyline drawn in (distance along it, z). Wall lines are\n"
      "fitted on the section's points and drawn with them.\n"
      "  --out FILE     .svg (1 unit = 1 m, scale bar), .dxf (R12, layer SECTION: POINT and\n"
      "                 LINE entities) or .ply (the section's 3D points, all fields)\n"
      "  --z Z          height of the horizontal section [m] (default 1.5)\n"
      "  --dz DZ        half thickness of the slice [m] (default 0.1)\n"
      "  --line ...     vertical section along this polyline (world x,y pairs) [m]\n"
      "  --width W      half width of the vertical section's band [m] (default 0.1)\n"
      "  --walls FILE   also write the wall lines as JSON (ends, length, points, rms, spread)\n"
      "  --cell C       draw one point per C x C m cell in SVG/DXF (default 0: every point)\n";
  c.flags.options = {"out", "z", "dz", "line", "width", "walls", "cell"};
  c.run = runSection;
  return {c};
}

}  // namespace traverse::cli
