// A measured cloud as a mesh: the simulated lab-13m reference (the empty building as the
// backpack sees it: walls, floor, ceiling, pillars) with its door and windows open (their
// leaf and panes' points left out) meshed by advancing front reconstruction, then decimated.
// The triangles lie on the measured surfaces (their centres within a few cm of the reference
// points: the mesh spans no empty space) and the openings stay holes (a line through each
// crosses no triangle; one through the wall beside it crosses the wall).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "CliRun.hpp"
#include "SceneReference.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"
#include "mesh/CloudMesh.hpp"
#include "mesh/MeshFile.hpp"
#include "sim/Scene.hpp"
#include "spatial/PointGrid.hpp"

namespace traverse::mesh {
namespace {

const PointCloud& lab() {
  static const PointCloud cloud = [] {
    const PointCloud all = test::sceneReference("lab-13m").cloud;
    std::vector<std::uint32_t> kept;
    for (std::uint32_t i = 0; i < all.size(); ++i) {
      const auto c = static_cast<sim::SurfaceClass>(all.label[i]);
      if (c != sim::SurfaceClass::Door && c != sim::SurfaceClass::Window) kept.push_back(i);
    }
    return selectPoints(all, kept);
  }();
  return cloud;
}

// Per triangle the distance from its centre to the nearest reference point [m], sorted.
std::vector<double> centreDistances(const TriangleMesh& m, const PointCloud& ref) {
  spatial::PointGrid grid(ref.positions, 0.1f);
  std::vector<double> d;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    const Eigen::Vector3f q = (c - ref.origin).cast<float>();
    const auto i = grid.nearest(q, 1.0f);
    d.push_back(i < 0 ? 1.0 : (grid.point(static_cast<std::uint32_t>(i)) - q).norm());
  }
  std::sort(d.begin(), d.end());
  return d;
}

// lab-13m's windows (wall y = 5.6 m, 0.2 m thick; 1.5 m wide from x = 1.0, 5.5 and 10.0 m,
// sill 0.9 m, head 2.0 m), its door (wall y = -0.1 m; 1.0 m wide from x = 11.5 m, 2.1 m
// high) and the walls beside them.
void checkOpeningsOpen(const TriangleMesh& m) {
  for (double x : {1.75, 6.25, 10.75}) {
    const Eigen::Vector3d in(x, 5.2, 1.45), out(x, 6.0, 1.45);
    EXPECT_EQ(segmentCrossings(m, in, out), 0u) << "window at x = " << x << " m is closed";
  }
  EXPECT_EQ(segmentCrossings(m, {12.0, 0.3, 1.05}, {12.0, -0.5, 1.05}), 0u) << "door closed";
  for (double x : {3.5, 8.0}) {
    const Eigen::Vector3d in(x, 5.2, 1.45), out(x, 6.0, 1.45);
    EXPECT_GE(segmentCrossings(m, in, out), 1u) << "the wall at x = " << x << " m is open";
  }
  EXPECT_GE(segmentCrossings(m, {10.0, 0.3, 1.05}, {10.0, -0.5, 1.05}), 1u) << "wall open";
}

void report(const char* what, const TriangleMesh& m, const std::vector<double>& d) {
  std::cout << what << ": " << m.triangles.size() << " triangles; centre to reference median "
            << d[d.size() / 2] << " m, 95 % " << d[d.size() * 95 / 100] << " m, 99 % "
            << d[d.size() * 99 / 100] << " m\n";
}

TEST(CloudMesh, Lab13mMeshLiesOnTheSurfacesAndKeepsItsOpeningsOpen) {
  CloudMeshSettings s;
  s.voxel = 0.05;
  auto r = meshCloud(lab(), s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::cout << lab().size() << " reference points, " << r->points << " meshed\n";
  const auto d = centreDistances(r->mesh, lab());
  report("reconstructed", r->mesh, d);
  // A triangle between neighbouring 5 cm voxel centroids has its centre within a few cm of a
  // point; one bridging empty space (a window, a room) would not. Measured 95 % 9.4 mm, 99 %
  // 12.5 mm (181,785 triangles from 91,512 points): bounds 2 and 3 cm.
  EXPECT_LE(d[d.size() * 95 / 100], 0.02);
  EXPECT_LE(d[d.size() * 99 / 100], 0.03);
  checkOpeningsOpen(r->mesh);

  s.targetFaces = 20000;
  auto small = meshCloud(lab(), s);
  ASSERT_TRUE(small.ok()) << small.error().message;
  const auto ds = centreDistances(small->mesh, lab());
  report("decimated", small->mesh, ds);
  // Edge collapse stops on an edge count (3/2 per triangle): measured 19,812 triangles.
  EXPECT_LE(small->mesh.triangles.size(), 22000u);
  EXPECT_GE(small->mesh.triangles.size(), 18000u);
  // Larger triangles on the same planes: measured 95 % 12.8 mm, 99 % 15.5 mm; bounds 2.5 and
  // 3 cm.
  EXPECT_LE(ds[ds.size() * 95 / 100], 0.025);
  EXPECT_LE(ds[ds.size() * 99 / 100], 0.03);
  checkOpeningsOpen(small->mesh);
}

TEST(CloudMeshCli, MeshCommandWritesTheMeshAndRefusesBadInput) {
  const std::string dir = test::scratchDir();
  ASSERT_TRUE(writeCloudFile(dir + "/lab.ply", lab()).ok());
  auto r = test::traverseCli({"mesh", dir + "/lab.ply", "--out", dir + "/lab-mesh.ply", "--voxel",
                              "0.1", "--target-faces", "5000"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::cout << r.out;
  EXPECT_NE(r.out.find("triangles reconstructed"), std::string::npos) << r.out;
  auto back = readMeshes(dir + "/lab-mesh.ply");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), 1u);
  EXPECT_LE(back->front().triangles.size(), 5500u);
  EXPECT_EQ(test::traverseCli({"mesh", dir + "/lab.ply"}).code, 2);
  EXPECT_EQ(test::traverseCli({"mesh", dir + "/lab.ply", "--out", dir + "/x.txt"}).code, 2);
  EXPECT_EQ(test::traverseCli({"mesh", dir + "/missing.ply", "--out", dir + "/x.ply"}).code, 1);
}

}  // namespace
}  // namespace traverse::mesh
