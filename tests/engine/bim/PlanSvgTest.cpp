// The plan as an SVG drawing at a scale (issue 14 item 4), written by the command line and
// read by python3's xml.etree (a reader that is not ours): the four groups, one element per
// wall, opening, room and dimension, and every wall drawn at its plan length x 1000 / scale
// mm (3-decimal coordinates: within 2 um of paper).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "CliRun.hpp"
#include "ScenePlans.hpp"
#include "TestData.hpp"
#include "bim/PlanJson.hpp"
#include "bim/PlanSvg.hpp"
#include "core/AtomicFile.hpp"

namespace traverse::bim {
namespace {

// Per line: "groups", then counts, then per wall its drawn length and data-length.
const char* const kReadSvg = R"(import math, sys
import xml.etree.ElementTree as ET
ns = {'s': 'http://www.w3.org/2000/svg'}
root = ET.parse(sys.argv[1]).getroot()
print(','.join(sorted(g.get('id') for g in root.findall('s:g', ns))))
def of(group, tag, cls):
    return [e for e in root.findall("s:g[@id='%s']/s:%s" % (group, tag), ns) if e.get('class') == cls]
print(len(of('walls', 'polygon', 'wall')), len(of('openings', 'polygon', 'opening')),
      len(of('rooms', 'polygon', 'room')), len(of('dimensions', 'line', 'dimension')),
      len(of('rooms', 'text', 'room-name')))
vb = [float(v) for v in root.get('viewBox').split()]
print(vb[2], vb[3], root.get('width'), root.get('height'))
for w in of('walls', 'polygon', 'wall'):
    p = [tuple(map(float, q.split(','))) for q in w.get('points').split()]
    print(w.get('id'), math.dist(p[0], p[1]), math.dist(p[1], p[2]), w.get('data-length'))
for t in of('rooms', 'text', 'room-name'):
    print('room', t.text.replace(' ', '_'))
)";

TEST(PlanSvg, Flat4RoomsAtOneToFiftyReadByPythonToScale) {
  std::string probe;
  if (test::runCommand("python3 -c 'import xml.etree.ElementTree' 2>&1", &probe) != 0) {
    GTEST_FAIL() << "python3 with xml.etree is needed to read the SVG back: " << probe;
  }
  const double scale = 50;
  const auto plan = test::seedPlan("flat-4-rooms");
  const std::string dir = test::scratchDir();
  ASSERT_TRUE(writeFileAtomically(dir + "/plan.json", planToJson(plan)).ok());
  ASSERT_TRUE(writeFileAtomically(dir + "/read_svg.py", kReadSvg).ok());
  auto r = test::traverseCli(
      {"export", dir + "/plan.json", "--svg", dir + "/plan.svg", "--scale", "50"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::cout << r.out;
  std::string text;
  ASSERT_EQ(test::runCommand("python3 " + dir + "/read_svg.py " + dir + "/plan.svg 2>&1", &text), 0)
      << text;
  std::istringstream in(text);
  std::string groups, width, height;
  std::size_t walls = 0, openings = 0, rooms = 0, dims = 0, names = 0;
  double vbW = 0, vbH = 0;
  ASSERT_TRUE(in >> groups >> walls >> openings >> rooms >> dims >> names >> vbW >> vbH >> width >>
              height)
      << text;
  EXPECT_EQ(groups, "dimensions,openings,rooms,walls");
  std::size_t planOpenings = 0;
  for (const auto& w : plan.walls) planOpenings += w.openings.size();
  EXPECT_EQ(walls, plan.walls.size());
  EXPECT_EQ(openings, planOpenings);
  EXPECT_EQ(rooms, plan.rooms.size());
  EXPECT_EQ(names, plan.rooms.size());
  EXPECT_EQ(dims, plan.walls.size());
  // The page in mm is the viewBox: one unit is one paper millimetre.
  EXPECT_NEAR(std::stod(width), vbW, 1e-3);
  EXPECT_NEAR(std::stod(height), vbH, 1e-3);
  EXPECT_EQ(width.substr(width.size() - 2), "mm");
  for (std::size_t k = 0; k < plan.walls.size(); ++k) {
    std::string id, dataLength;
    double drawn = 0, across = 0;
    ASSERT_TRUE(in >> id >> drawn >> across >> dataLength) << text;
    EXPECT_EQ(id, "wall-" + std::to_string(k + 1));
    EXPECT_NEAR(drawn, plan.walls[k].length() * 1000 / scale, 0.002) << id;
    EXPECT_NEAR(across, plan.walls[k].thickness * 1000 / scale, 0.002) << id;
    EXPECT_NEAR(std::stod(dataLength), plan.walls[k].length(), 5e-4) << id;
  }
  std::string tag, room;
  ASSERT_TRUE(in >> tag >> room) << text;
  EXPECT_EQ(room, "Room_A_15.98_m\u00b2");
  EXPECT_NE(text.find("room Hall_13.56_m\u00b2"), std::string::npos) << text;
}

TEST(PlanSvg, BadScaleAndEmptyPlansAreRefused) {
  EXPECT_FALSE(planToSvg(test::seedPlan("lab-13m"), {0.0}).ok());
  EXPECT_FALSE(planToSvg(FloorPlan{}).ok());
  const std::string dir = test::scratchDir();
  ASSERT_TRUE(writeFileAtomically(dir + "/plan.json", planToJson(test::seedPlan("lab-13m"))).ok());
  EXPECT_EQ(
      test::traverseCli({"export", dir + "/plan.json", "--svg", dir + "/p.svg", "--scale", "-5"})
          .code,
      2);
}

}  // namespace
}  // namespace traverse::bim
