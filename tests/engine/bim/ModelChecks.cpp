#include "ModelChecks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

#include "bim/IfcCheck.hpp"
#include "bim/IfcWriter.hpp"
#include "MeshChecks.hpp"
#include "core/AtomicFile.hpp"
#include "NpmReaders.hpp"
#include "TestData.hpp"

namespace traverse::test {

using namespace traverse::bim;

double wallVolume(const Wall& w) {
  double holes = 0;
  for (const auto& o : w.openings) holes += o.width * o.height * w.thickness;
  return w.length() * w.thickness * w.height - holes;
}

Eigen::AlignedBox3d wallBox(const Wall& w, double floor) {
  const Eigen::Vector2d u = w.direction(), n(-u.y(), u.x());
  const Eigen::Vector2d half = n * (w.thickness / 2);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(w.start + half), Eigen::Vector2d(w.start - half),
                                   Eigen::Vector2d(w.end + half), Eigen::Vector2d(w.end - half)}) {
    box.extend(Eigen::Vector3d(p.x(), p.y(), floor));
    box.extend(Eigen::Vector3d(p.x(), p.y(), floor + w.height));
  }
  return box;
}

std::string writeIfc(const FloorPlan& plan, const std::string& name, IfcSchema schema) {
  IfcSettings s;
  s.schema = schema;
  s.fileName = name + ".ifc";
  auto text = planToIfc(plan, s);
  EXPECT_TRUE(text.ok()) << text.error().message;
  const std::string path = testScratchDir("ifc") + "/" + name + ".ifc";
  EXPECT_TRUE(writeFileAtomically(path, text ? *text : std::string()).ok());
  return path;
}

std::map<std::string, std::vector<WebIfcMesh>> webIfcMeshes(const std::string& ifc) {
  std::map<std::string, std::vector<WebIfcMesh>> out;
  const std::string modules = npmRootWith({"web-ifc"});
  if (modules.empty()) {
    ADD_FAILURE() << npmReaderMissing("npm's web-ifc");
    return out;
  }
  std::string text;
  const int rc = runCommand("NODE_PATH='" + modules + "' node " + sourceDir() +
                                "/tests/interop/ifc_meshes.js '" + ifc + "' 2>&1",
                            &text);
  EXPECT_EQ(rc, 0) << text;
  std::istringstream in(text);
  std::string type;
  WebIfcMesh m;
  while (in >> type >> m.id >> m.triangles >> m.volume >> m.lo.x() >> m.lo.y() >> m.lo.z() >>
         m.hi.x() >> m.hi.y() >> m.hi.z()) {
    out[type].push_back(m);
  }
  return out;
}

void checkModel(const FloorPlan& plan, const std::string& name, IfcSchema schema) {
  const std::string ifc = writeIfc(plan, name, schema);
  const bool ifc4 = schema == IfcSchema::Ifc4;
  const std::string wallType = ifc4 ? "IFCWALL" : "IFCWALLSTANDARDCASE";
  auto report = checkIfcFile(ifc);
  ASSERT_TRUE(report.ok()) << report.error().message;
  for (const auto& e : report->errors) ADD_FAILURE() << e;
  EXPECT_TRUE(report->warnings.empty());
  std::size_t openings = 0, fillings = 0;
  for (const auto& w : plan.walls) {
    openings += w.openings.size();
    for (const auto& o : w.openings) fillings += o.kind != Opening::Kind::Passage;
  }
  EXPECT_EQ(report->counts[wallType], plan.walls.size());
  EXPECT_EQ(report->counts[ifc4 ? "IFCWALLSTANDARDCASE" : "IFCWALL"], 0u);
  EXPECT_EQ(report->counts["IFCOWNERHISTORY"], ifc4 ? 0u : 1u);
  EXPECT_EQ(report->counts["IFCOPENINGELEMENT"], openings);
  EXPECT_EQ(report->counts["IFCDOOR"] + report->counts["IFCWINDOW"], fillings);
  EXPECT_EQ(report->counts["IFCSPACE"], plan.rooms.size());
  EXPECT_EQ(report->counts["IFCSLAB"], 2 * plan.rooms.size());
  EXPECT_EQ(report->counts["IFCCOLUMN"], plan.columns.size());

  // IFC++ reads it back with the same instances of every type our check counted.
#ifdef IFCPP_COUNTS
  // IFC++ 2019 knows IFC4 only: it reads a 2X3 file's instances as IFC4 ones, so its counts
  // say nothing of a 2X3 file (web-ifc, which reads both, meshes it below).
  if (ifc4) {
  std::string counts;
  EXPECT_EQ(runCommand(std::string(IFCPP_COUNTS) + " '" + ifc + "' 2>/dev/null", &counts), 0);
  std::istringstream in(counts);
  std::map<std::string, std::size_t> ifcpp;
  std::string type;
  std::size_t count = 0;
  while (in >> type >> count) ifcpp[type] = count;
  for (const auto& [t, c] : report->counts) {
    EXPECT_EQ(ifcpp[t], c) << "IFC++ read back another count of " << t;
  }
  for (const auto& [t, c] : ifcpp) EXPECT_EQ(report->counts.count(t), 1u) << "IFC++ found " << t;
  }
#else
  ADD_FAILURE() << "IFC++ is not installed (libifcplusplus-dev): run installer/install-deps.sh";
#endif
  auto meshes = webIfcMeshes(ifc);
  const auto& walls = meshes[wallType];
  ASSERT_EQ(walls.size(), plan.walls.size());
  double worstVolume = 0, worstBox = 0;
  std::size_t cut = 0;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const auto& w = plan.walls[k];
    const double box = w.length() * w.thickness * w.height;
    const double expected = wallVolume(w), holes = box - expected;
    worstVolume = std::max(worstVolume, std::abs(walls[k].volume - expected));
    if (!w.openings.empty()) {
      ++cut;
      EXPECT_LT(walls[k].volume, box - 0.5 * holes) << "wall " << k << " is not cut";
    }
    EXPECT_NEAR(walls[k].volume, expected, 1e-4 * box + 1e-6) << "wall " << k;
    const auto e = wallBox(w, plan.storeys[0].floor);
    worstBox = std::max({worstBox, (walls[k].lo - e.min()).cwiseAbs().maxCoeff(),
                         (walls[k].hi - e.max()).cwiseAbs().maxCoeff()});
  }
  std::cout << name << ": " << walls.size() << " walls (" << cut << " with openings cut), "
            << "worst volume error " << worstVolume << " m3, worst bounding box error "
            << worstBox << " m; " << meshes["IFCDOOR"].size() << " doors, "
            << meshes["IFCWINDOW"].size() << " windows, " << meshes["IFCSPACE"].size()
            << " spaces meshed\n";
  EXPECT_LE(worstBox, 0.001);
  EXPECT_EQ(meshes["IFCSPACE"].size(), plan.rooms.size());
  for (std::size_t k = 0; k < meshes["IFCSPACE"].size() && k < plan.rooms.size(); ++k) {
    const auto& r = plan.rooms[k];
    EXPECT_NEAR(meshes["IFCSPACE"][k].volume, r.area * r.height, 1e-4 * r.area * r.height);
  }
}

}  // namespace traverse::test
