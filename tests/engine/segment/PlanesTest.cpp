// Plane extraction: synthetic pieces, then the lab-13m scene's reference cloud (13.0 x 5.5 x
// 2.3 m, pillars, windows, furniture) scored against the scene's walls, floor and ceiling, as
// sampled (the reference) and with 1.5 cm of Gaussian noise (what a SLAM cloud looks like).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "SceneReference.hpp"
#include "segment/Planes.hpp"
#include "sim/Simulator.hpp"

namespace traverse {
namespace {

using segment::Plane;
using segment::PlaneClass;
using segment::PlaneResult;

// A w x h patch of points `step` apart on the plane through `corner` spanned by a and b.
void patch(std::vector<Eigen::Vector3f>& out, const Eigen::Vector3f& corner,
           const Eigen::Vector3f& a, const Eigen::Vector3f& b, float w, float h, float step) {
  for (float s = 0; s <= w; s += step) {
    for (float t = 0; t <= h; t += step) out.push_back(corner + a * s + b * t);
  }
}

TEST(Planes, EmptyCloudAndBadSettingsAreInvalid) {
  auto r = segment::extractPlanes({});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::Invalid);
  segment::PlaneSettings s;
  s.threshold = 0;
  r = segment::extractPlanes({Eigen::Vector3f::Zero()}, s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::Invalid);
}

TEST(Planes, CoplanarPiecesAreSplitAndSmallOnesDropped) {
  std::vector<Eigen::Vector3f> pts;
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY();
  patch(pts, {0, 0, 0.5f}, x, y, 2, 2, 0.02f);     // 4 m2
  patch(pts, {3, 0, 0.5f}, x, y, 1.5f, 2, 0.02f);  // 3 m2, 1 m away, same plane
  const std::size_t small = pts.size();
  patch(pts, {6, 0, 0.5f}, x, y, 0.3f, 0.3f, 0.02f);  // 0.09 m2 < minArea
  auto r = segment::extractPlanes(pts);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->planes.size(), 2u);
  for (const Plane& p : r->planes) {
    EXPECT_NEAR(p.normal.z(), 1.0, 1e-6);
    EXPECT_NEAR(p.d, 0.5, 1e-4);
  }
  EXPECT_GT(r->planes[0].area, r->planes[1].area);
  // 4 m2 on 0.2 m cells: 10 to 11 cells a side, as the edges fall (4.0 .. 4.84 m2)
  EXPECT_NEAR(r->planes[0].area, 4.42, 0.43);
  EXPECT_EQ(r->planeId[small], -1);
  EXPECT_NE(r->planeId[0], r->planeId[small - 1]);
}

// An L-shaped floor: its outline is concave (six corners), counter-clockwise, on the plane, and
// encloses exactly the occupied cells' area (no holes).
TEST(Planes, AnLShapedFloorHasASixCornerOutline) {
  std::vector<Eigen::Vector3f> pts;
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY();
  patch(pts, {0.01f, 0.01f, 0}, x, y, 3.97f, 1.97f, 0.02f);  // 4 x 2 m
  patch(pts, {0.01f, 2.01f, 0}, x, y, 1.97f, 1.97f, 0.02f);  // 2 x 2 m on its left end
  auto r = segment::extractPlanes(pts);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->planes.size(), 1u);
  const Plane& p = r->planes[0];
  EXPECT_EQ(p.hull.size(), 6u);
  double area = 0;
  for (std::size_t k = 0; k < p.hull.size(); ++k) {
    const auto& a = p.hull[k];
    const auto& b = p.hull[(k + 1) % p.hull.size()];
    area += 0.5 * (a.x() * b.y() - b.x() * a.y());
    EXPECT_NEAR(a.z(), 0.0, 1e-6);
  }
  EXPECT_NEAR(area, p.area, 1e-6);  // counter-clockwise about +z: positive
  // 8 + 4 m2 plus the cells straddling the edges: about half a cell (0.1 m) times the 16 m
  // perimeter on the grid through the centroid. Measured 13.64 m2.
  EXPECT_NEAR(p.area, 12.0 + 16 * 0.1, 0.3);
}

// The lab's reference cloud (no people: the empty building), once per process.
const PointCloud& labReference() {
  static const PointCloud cloud = test::sceneReference("lab-13m", 3).cloud;
  return cloud;
}

const sim::Scene& labScene() {
  static const sim::Scene scene = *sim::loadScene("lab-13m");
  return scene;
}

// The plane of class c whose normal is within 2 deg of `axis` and offset nearest `d`.
const Plane* nearest(const PlaneResult& r, PlaneClass c, const Eigen::Vector3d& axis, double d) {
  const Plane* best = nullptr;
  for (const auto& p : r.planes) {
    if (p.planeClass != c || std::abs(p.normal.dot(axis)) < std::cos(2.0 * M_PI / 180)) continue;
    if (!best || std::abs(p.d - d) < std::abs(best->d - d)) best = &p;
  }
  return best;
}

// Two planes of one class, parallel within 5 deg, 1 cm to 0.2 m apart (not pieces of one
// surface), with overlapping boxes: a ghost. For scenes without walls thinner than 0.2 m.
int ghosts(const PlaneResult& r) {
  int count = 0;
  for (std::size_t a = 0; a < r.planes.size(); ++a) {
    for (std::size_t b = a + 1; b < r.planes.size(); ++b) {
      const Plane &p = r.planes[a], &q = r.planes[b];
      if (p.planeClass != q.planeClass || p.normal.dot(q.normal) < std::cos(5 * M_PI / 180))
        continue;
      if (std::abs(p.d - q.d) > 0.2 || std::abs(p.d - q.d) < 0.01) continue;
      Eigen::AlignedBox3d bp, bq;
      for (const auto& h : p.hull) bp.extend(h);
      for (const auto& h : q.hull) bq.extend(h);
      // Boxes of coplanar planes are flat: widen them across the normal by the gap.
      const Eigen::Vector3d pad = p.normal.cwiseAbs() * 0.21;
      bp.min() -= pad;
      bp.max() += pad;
      if (bp.intersects(bq)) {
        ADD_FAILURE() << "ghost: planes " << p.id << " and " << q.id << " (" << p.d << ", " << q.d
                      << " m, " << p.area << " and " << q.area << " m2, boxes "
                      << bp.min().transpose() << " .. " << bp.max().transpose() << " and "
                      << bq.min().transpose() << " .. " << bq.max().transpose() << ")";
        ++count;
      }
    }
  }
  return count;
}

// The lab's wall faces inside the room: x = 0, x = 13, y = 0, y = 5.5 (the scene's walls are
// 0.2 m thick around centre lines at -0.1, 13.1, -0.1 and 5.6).
struct Face {
  Eigen::Vector3d axis;
  double d;
};
std::vector<Face> labFaces() {
  std::vector<Face> faces;
  const Eigen::Vector2d centre = labScene().footprint().center();
  for (const auto& w : labScene().walls) {
    const bool alongX = std::abs(w.from.y() - w.to.y()) < 1e-9;
    const double c = alongX ? w.from.y() : w.from.x();
    const double inside = alongX ? centre.y() : centre.x();
    const double face = c + (inside > c ? 0.5 : -0.5) * w.thickness;
    faces.push_back({alongX ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX(), face});
  }
  return faces;
}

void print(const PlaneResult& r, std::size_t points) {
  int count[5] = {};
  for (const auto& p : r.planes) ++count[static_cast<int>(p.planeClass)];
  std::cout << r.planes.size() << " planes (" << count[0] << " floor, " << count[1] << " ceiling, "
            << count[2] << " wall, " << count[3] << " pillar, " << count[4] << " other), "
            << r.assigned << " of " << points << " points\n";
  for (const auto& p : r.planes) {
    std::cout << "  " << p.id << " " << segment::planeClassName(p.planeClass) << " n ("
              << p.normal.transpose() << ") d " << p.d << " area " << p.area << " rms " << p.rms
              << " w " << p.width << " h " << p.height << "\n";
  }
}

// Scores r against the lab: `level` [m] bounds the floor's and the ceiling's offsets, `wall`
// [m] the walls' offsets, the distances between opposite walls and the free-standing
// pillars' faces, of which at least `minPillarFaces` of 8 must be pillar planes.
void expectLab(const PlaneResult& r, double level, double wall, int minPillarFaces) {
  const sim::Scene& scene = labScene();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Plane* floor = nearest(r, PlaneClass::Floor, z, scene.floorZ);
  const Plane* ceiling = nearest(r, PlaneClass::Ceiling, z, scene.floorZ + scene.ceilingHeight);
  ASSERT_TRUE(floor && ceiling);
  std::cout << "floor d " << floor->d << ", ceiling d " << ceiling->d << "\n";
  EXPECT_NEAR(floor->d, scene.floorZ, level);
  EXPECT_NEAR(ceiling->d, scene.floorZ + scene.ceilingHeight, level);
  std::vector<double> found;
  for (const Face& f : labFaces()) {
    const Plane* w = nearest(r, PlaneClass::Wall, f.axis, f.d);
    ASSERT_TRUE(w) << "no wall near " << f.d;
    std::cout << "wall face " << f.d << ": d " << w->d << " (" << w->area << " m2)\n";
    EXPECT_NEAR(w->d, f.d, wall);
    found.push_back(w->d);
  }
  // Opposite walls: the lab's truth length 13.0 and width 5.5 (Table 2).
  std::cout << "length " << found[3] - found[2] << ", width " << found[1] - found[0] << "\n";
  EXPECT_NEAR(found[3] - found[2], 13.0, wall);
  EXPECT_NEAR(found[1] - found[0], 5.5, wall);
  EXPECT_EQ(ghosts(r), 0);
  int count[5] = {};
  for (const auto& p : r.planes) ++count[static_cast<int>(p.planeClass)];
  EXPECT_GE(count[0], 1);
  EXPECT_LE(count[0], 3);  // the floor, perhaps a piece cut off behind furniture
  EXPECT_GE(count[1], 1);
  EXPECT_LE(count[1], 3);
  EXPECT_GE(count[2], 4);
  EXPECT_GE(count[3], 4);  // 4 pillars, 2-3 visible faces each
  // The free-standing pillars' faces (scene blocks of class pillar clear of the walls).
  int pillarFaces = 0, onPillar = 0;
  for (const auto& b : scene.blocks) {
    if (b.surface != sim::SurfaceClass::Pillar || b.max.y() > 5.4) continue;
    for (const Face& f :
         {Face{Eigen::Vector3d::UnitX(), b.min.x()}, Face{Eigen::Vector3d::UnitX(), b.max.x()},
          Face{Eigen::Vector3d::UnitY(), b.min.y()}, Face{Eigen::Vector3d::UnitY(), b.max.y()}}) {
      ++pillarFaces;
      const Plane* p = nearest(r, PlaneClass::Pillar, f.axis, f.d);
      if (p && std::abs(p->d - f.d) <= wall) ++onPillar;
    }
  }
  std::cout << onPillar << " of " << pillarFaces << " free-standing pillar faces found\n";
  EXPECT_GE(onPillar, minPillarFaces);
}

TEST(PlanesLab, ReferenceCloudGivesTheSceneGeometry) {
  const PointCloud& cloud = labReference();
  ASSERT_GT(cloud.size(), 100000u);
  auto r = segment::extractPlanes(cloud.positions);
  ASSERT_TRUE(r.ok()) << r.error().message;
  print(*r, cloud.size());
  // Measured: floor 0, ceiling 2.3000, walls within 0.1 mm, 13.000 x 5.500 m, the pillars'
  // 8 faces; 5 mm bounds.
  expectLab(*r, 0.005, 0.005, 8);
}

TEST(PlanesLab, NoisyCloudGivesTheSceneGeometry) {
  std::vector<Eigen::Vector3f> noisy = labReference().positions;
  std::mt19937 rng(13);
  std::normal_distribution<float> noise(0.0f, 0.015f);
  for (auto& p : noisy) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
  auto r = segment::extractPlanes(noisy);
  ASSERT_TRUE(r.ok()) << r.error().message;
  print(*r, noisy.size());
  // Measured: floor -0.9 mm, ceiling -0.4 mm; walls -5.9, +2.5, -2.3, +3.6 mm; 13.0059 x
  // 5.5084 m; 6 of the pillars' 8 faces within 1.5 cm (0.4 m wide faces: few flat cells).
  // Bounds: 1 cm on the levels, 1.5 cm (the noise's sigma) on the walls, 5 pillar faces.
  expectLab(*r, 0.01, 0.015, 5);
}

// A scene's reference cloud and its truth dimensions (no people).
using SceneCloud = test::SceneReference;

// Both faces of every axis-aligned wall and the vertical faces of every block.
std::vector<Face> faces(const sim::Scene& scene) {
  std::vector<Face> out;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  for (const auto& w : scene.walls) {
    const bool alongX = std::abs(w.from.y() - w.to.y()) < 1e-9;
    const double c = alongX ? w.from.y() : w.from.x();
    for (const double side : {-0.5, 0.5}) out.push_back({alongX ? y : x, c + side * w.thickness});
  }
  for (const auto& b : scene.blocks) {
    for (const double v : {b.min.x(), b.max.x()}) out.push_back({x, v});
    for (const double v : {b.min.y(), b.max.y()}) out.push_back({y, v});
  }
  return out;
}
SceneCloud sceneCloud(const std::string& name) {
  return test::sceneReference(name);
}

// The largest distance of a wall plane from the nearest parallel face of the scene's walls
// and blocks; each wall plane must lie within 1 cm of one (else it is a ghost).
double worstWallGap(const PlaneResult& r, const sim::Scene& scene) {
  const auto sceneFaces = faces(scene);
  double worst = 0;
  for (const auto& p : r.planes) {
    if (p.planeClass != PlaneClass::Wall) continue;
    double gap = 1e9;
    for (const auto& f : sceneFaces) {
      if (std::abs(p.normal.dot(f.axis)) > 0.999) gap = std::min(gap, std::abs(p.d - f.d));
    }
    EXPECT_LT(gap, 0.01) << "wall plane " << p.id << " at d " << p.d << " is on no face";
    worst = std::max(worst, gap);
  }
  return worst;
}

// The offset of the vertical plane (along z: the floor or ceiling) through `end` [m] with
// its normal along `axis`: the plane nearest to it within 5 cm, or NaN. Any vertical class:
// the hall's walls are seen in a band about 1 m high only (the reference keeps what a
// sensor in the 1.2 m hall sees within 20 deg of level), too low for the class wall.
double surfaceAt(const PlaneResult& r, const Eigen::Vector3d& end, const Eigen::Vector3d& axis) {
  double best = std::nan(""), bestGap = 0.05;
  for (const auto& p : r.planes) {
    const bool level = axis.z() > 0.5;
    const bool right =
        level ? (p.planeClass == PlaneClass::Floor || p.planeClass == PlaneClass::Ceiling)
              : (p.planeClass != PlaneClass::Floor && p.planeClass != PlaneClass::Ceiling);
    if (!right || std::abs(p.normal.dot(axis)) < std::cos(2.0 * M_PI / 180)) continue;
    const double gap = std::abs(p.normal.dot(end) - p.d);
    if (gap < bestGap) {
      bestGap = gap;
      best = p.d * (p.normal.dot(axis) < 0 ? -1 : 1);
    }
  }
  return best;
}

// corridor-55m (seed 000's 55.79 m corridor, rooms off it, 12 s with the reference): every
// truth dimension between two found planes except the entrances, whose reveals (0.2 x 2.1 m)
// are under the 0.5 m2 least area.
TEST(PlanesScenes, Corridor55mGivesItsTruthDimensions) {
  const SceneCloud corridor = sceneCloud("corridor-55m");
  auto r = segment::extractPlanes(corridor.cloud.positions);
  ASSERT_TRUE(r.ok()) << r.error().message;
  print(*r, corridor.cloud.size());
  int found = 0;
  for (const auto& m : corridor.truth) {
    if (!m.complete || m.truth.name.rfind("entrance", 0) == 0) continue;
    const double a = surfaceAt(*r, m.from, m.truth.axis), b = surfaceAt(*r, m.to, m.truth.axis);
    std::cout << m.truth.name << ": truth " << m.truth.value << ", planes " << std::abs(b - a)
              << "\n";
    ASSERT_FALSE(std::isnan(a) || std::isnan(b)) << m.truth.name << ": a surface is missing";
    // Measured: all within 0.1 mm but corridor width 3 (4.5216 for 4.53 m: 8.4 mm). Bound
    // 1 cm, 1.6 mm above it: the reference is the same on every CPU (ray distances in
    // double) and the extraction has no run-time kernel choice, so the figure does not move.
    EXPECT_NEAR(std::abs(b - a), m.truth.value, 0.01) << m.truth.name;
    ++found;
  }
  EXPECT_GE(found, 8);
  const double worst = worstWallGap(*r, corridor.scene);
  std::cout << "wall planes: at most " << worst << " m off a face\n";  // measured 8.4 mm
}

// Every truth dimension of flat-4-rooms (four rooms off a hall) between two found planes.
TEST(PlanesScenes, FlatOfFourRoomsGivesItsTruthDimensions) {
  const SceneCloud flat = sceneCloud("flat-4-rooms");
  auto r = segment::extractPlanes(flat.cloud.positions);
  ASSERT_TRUE(r.ok()) << r.error().message;
  print(*r, flat.cloud.size());
  int found = 0, missing = 0;
  for (const auto& m : flat.truth) {
    if (!m.complete) continue;
    const Eigen::Vector3d axis = m.truth.axis;
    const double a = surfaceAt(*r, m.from, axis), b = surfaceAt(*r, m.to, axis);
    std::cout << m.truth.name << ": truth " << m.truth.value << ", planes " << std::abs(b - a)
              << "\n";
    if (std::isnan(a) || std::isnan(b)) {
      ++missing;
      continue;
    }
    ++found;
    EXPECT_NEAR(std::abs(b - a), m.truth.value, 0.01) << m.truth.name;
  }
  // Measured: 10 of 11 within 3.7 mm (room C's length: its face at x = 4.5 is not found).
  EXPECT_GE(found, 10);
  EXPECT_LE(missing, 1);
  // No ghosts: the flat has 10 cm walls (both faces are real), so each wall plane must lie
  // on a face of the scene's walls or blocks. Measured: all within 3.7 mm.
  const double worst = worstWallGap(*r, flat.scene);
  std::cout << "wall planes: at most " << worst << " m off a face\n";
}

TEST(PlanesLab, SameResultOnOneOrTwoThreadsProgressAndCancel) {
  segment::PlaneSettings one, two;
  one.threads = 1;
  two.threads = 2;
  auto a = segment::extractPlanes(labReference().positions, one);
  auto b = segment::extractPlanes(labReference().positions, two);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->planeId, b->planeId);
  ASSERT_EQ(a->planes.size(), b->planes.size());
  for (std::size_t k = 0; k < a->planes.size(); ++k) {
    EXPECT_EQ(a->planes[k].normal, b->planes[k].normal);
    EXPECT_EQ(a->planes[k].d, b->planes[k].d);
    EXPECT_EQ(a->planes[k].hull, b->planes[k].hull);
  }
  std::vector<double> fractions;
  const Progress reporting([&](double f, const std::string&) { fractions.push_back(f); });
  ASSERT_TRUE(segment::extractPlanes(labReference().positions, two, reporting).ok());
  ASSERT_GE(fractions.size(), 3u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  Progress progress;
  progress.cancel();
  auto c = segment::extractPlanes(labReference().positions, {}, progress);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().kind, ErrorKind::Cancelled);
}

}  // namespace
}  // namespace traverse
