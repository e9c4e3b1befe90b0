// Section drawings read back by third-party parsers (Python's xml.etree for SVG, npm's
// dxf-parser for DXF, our PLY reader) and `traverse section` run end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "CliRun.hpp"
#include "MeasureFixture.hpp"
#include "NpmReaders.hpp"
#include "TestData.hpp"
#include "cli/Cli.hpp"
#include "io/cloud/CloudFile.hpp"
#include "measure/SectionExport.hpp"

namespace traverse::measure {
namespace {

using test::corridor;

std::string shell(const std::string& cmd) { return traverse::test::commandOutput(cmd); }

std::string writeScript(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

struct Cut {
  Section section;
  std::vector<WallLine> walls;
};

Cut verticalCut() {
  VerticalSectionSettings vs;
  vs.polyline = {{-1.0, 1.0}, {20.0, 1.0}, {20.0, 3.0}};
  vs.halfWidth = 0.03;
  auto s = verticalSection(corridor().cloud, vs);
  if (!s) throw std::runtime_error(s.error().message);
  auto w = extractWallLines(s->points);
  if (!w) throw std::runtime_error(w.error().message);
  return {std::move(*s), std::move(*w)};
}

TEST(SectionExport, SvgIsWellFormedWithOneElementPerPointAndWall) {
  const Cut cut = verticalCut();
  ASSERT_GT(cut.section.size(), 100u);
  ASSERT_GE(cut.walls.size(), 3u);  // floor, ceiling, the far wall
  const std::string dir = traverse::test::scratchDir();
  const std::string svg = dir + "/vertical.svg";
  auto d = writeSectionSvg(svg, cut.section, cut.walls);
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d->points, cut.section.size());
  const std::string script = writeScript(dir, "svg.py",
      "import sys, xml.etree.ElementTree as ET\n"
      "ns = {'s': 'http://www.w3.org/2000/svg'}\n"
      "root = ET.parse(sys.argv[1]).getroot()\n"
      "g = {e.get('id'): e for e in root.findall('s:g', ns)}\n"
      "print(len(g['points'].findall('s:circle', ns)), len(g['walls'].findall('s:line', ns)),\n"
      "      len(g['scale-bar'].findall('s:line', ns)), g['scale-bar'].find('s:text', ns).text,\n"
      "      root.get('viewBox').split()[2])\n");
  std::istringstream out(shell("/usr/bin/python3 " + script + " " + svg + " 2>&1"));
  std::size_t circles = 0, lines = 0, bars = 0;
  std::string barText, unit, viewWidth;
  ASSERT_TRUE(out >> circles >> lines >> bars >> barText >> unit >> viewWidth) << out.str();
  EXPECT_EQ(circles, cut.section.size());
  EXPECT_EQ(lines, cut.walls.size());
  EXPECT_EQ(bars, 1u);
  EXPECT_EQ(unit, "m");
  // The drawing spans the 23 m of the section line (plus margins) in metres.
  EXPECT_NEAR(std::stod(viewWidth), 21.0 + 1.0, 1.1);
}

TEST(SectionExport, DxfParsesInDxfParserWithPointsAndLinesOnLayerSection) {
  const std::string modules = traverse::test::npmRootWith({"dxf-parser"});
  if (modules.empty()) GTEST_FAIL() << traverse::test::npmReaderMissing("npm's dxf-parser");
  auto s = horizontalSection(corridor().cloud, {});
  ASSERT_TRUE(s.ok());
  auto walls = extractWallLines(s->points);
  ASSERT_TRUE(walls.ok());
  DrawingOptions options;
  options.cell = 0.02;
  const std::string dir = traverse::test::scratchDir();
  const std::string dxf = dir + "/plan.dxf";
  auto d = writeSectionDxf(dxf, *s, *walls, options);
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_GT(d->points, 1000u);
  EXPECT_LT(d->points, s->size());  // thinned
  const std::string script = writeScript(dir, "dxf.js",
      "const DxfParser = require('dxf-parser');\n"
      "const fs = require('fs');\n"
      "const dxf = new DxfParser().parseSync(fs.readFileSync(process.argv[2], 'utf8'));\n"
      "const count = t => dxf.entities.filter(e => e.type === t && e.layer === 'SECTION').length;\n"
      "const p = dxf.entities.find(e => e.type === 'POINT');\n"
      "console.log(count('POINT'), count('LINE'), dxf.entities.length,\n"
      "            Object.keys(dxf.tables.layer.layers).includes('SECTION') ? 1 : 0,\n"
      "            p.position.z, dxf.header['$ACADVER']);\n");
  std::istringstream out(
      shell("NODE_PATH='" + modules + "' node " + script + " " + dxf + " 2>&1"));
  std::size_t points = 0, lines = 0, total = 0, layer = 0;
  double z = 0;
  std::string version;
  ASSERT_TRUE(out >> points >> lines >> total >> layer >> z >> version) << out.str();
  EXPECT_EQ(points, d->points);
  EXPECT_EQ(lines, walls->size());
  EXPECT_EQ(total, points + lines);
  EXPECT_EQ(layer, 1u);
  EXPECT_DOUBLE_EQ(z, 1.5);
  EXPECT_EQ(version, "AC1009");
}

TEST(SectionExport, PlyHoldsTheSectionPointsWithTheirFields) {
  auto s = horizontalSection(corridor().cloud, {2.0, 0.05});
  ASSERT_TRUE(s.ok());
  const std::string dir = traverse::test::scratchDir();
  const std::string ply = dir + "/slice.ply";
  auto d = writeSection(ply, *s, {});
  ASSERT_TRUE(d.ok()) << d.error().message;
  auto back = readCloudFile(ply);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), s->size());
  EXPECT_TRUE(back->has(kLabel));
  const Bounds b = back->bounds();
  EXPECT_GE(b.min.z(), 1.95 - 1e-5);
  EXPECT_LE(b.max.z(), 2.05 + 1e-5);
  EXPECT_EQ(writeSection(dir + "/slice.txt", *s, {}).ok(), false);
}

using traverse::test::CliRun;
using traverse::test::traverseCli;

TEST(SectionCommand, CutsDrawsAndWritesTheWallsOfTheSimulatedCorridor) {
  const std::string dir = traverse::test::scratchDir();
  const CliRun r = traverseCli({"section", corridor().cloudPath, "--z", "1.5", "--dz", "0.1",
                                "--out", dir + "/plan.svg", "--walls", dir + "/walls.json",
                                "--cell", "0.05"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("horizontal section at z = 1.500 +- 0.100 m"), std::string::npos) << r.out;
  ASSERT_TRUE(std::filesystem::exists(dir + "/plan.svg"));
  std::ifstream in(dir + "/walls.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["section"]["kind"], "horizontal");
  EXPECT_GT(j["section"]["points"].get<std::size_t>(), 10000u);
  // The corridor's north face from x = 37 to the end wall at 55.79 (y = 4.53): one line
  // across its three closed doors, whose leaves 1 cm behind the face widen the band to 1 cm.
  bool found = false;
  for (const auto& w : j["walls"]) {
    const double y0 = w["from"][1], y1 = w["to"][1], x0 = w["from"][0], x1 = w["to"][0];
    if (std::abs(y0 - 4.53) < 0.002 && std::abs(y1 - 4.53) < 0.002 &&
        std::abs(x0 - 37.0) < 0.05 && std::abs(x1 - 55.79) < 0.05) {
      found = true;
      EXPECT_NEAR(w["spread"].get<double>(), 0.01, 0.002);
    }
  }
  EXPECT_TRUE(found) << j["walls"].dump();
  const CliRun v = traverseCli({"section", corridor().cloudPath, "--line", "-1,2,57,2",
                                "--width", "0.05", "--out", dir + "/long.dxf"});
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.out.find("vertical section along 58.000 m"), std::string::npos) << v.out;
}

TEST(SectionCommand, BadInputExitsWithAOneLineReason) {
  const std::string dir = traverse::test::scratchDir();
  const std::pair<std::vector<std::string>, int> cases[] = {
      {{"section", corridor().cloudPath, "--out", dir + "/x.png"}, 2},
      {{"section", corridor().cloudPath, "--out", dir + "/x.svg", "--dz", "-1"}, 2},
      {{"section", corridor().cloudPath, "--out", dir + "/x.svg", "--line", "1,2,3"}, 2},
      {{"section", corridor().cloudPath, "--out", dir + "/x.svg", "--z", "abc"}, 2},
      {{"section", corridor().cloudPath}, 2},
      {{"section", dir + "/missing.ply", "--out", dir + "/x.svg"}, 1},
      {{"section", corridor().cloudPath, "--out", dir + "/nodir/x.svg"}, 1}};
  for (const auto& [args, code] : cases) {
    const CliRun r = traverseCli(args);
    EXPECT_EQ(r.code, code) << args.back() << ": " << r.err;
    EXPECT_EQ(r.err.rfind("traverse section: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const CliRun h = traverseCli({"section", "--help"});
  EXPECT_EQ(h.code, 0);
  EXPECT_EQ(h.out.rfind("Usage: traverse section ", 0), 0u);
}

}  // namespace
}  // namespace traverse::measure
