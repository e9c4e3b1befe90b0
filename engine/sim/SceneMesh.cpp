#include "sim/SceneMesh.hpp"

namespace traverse::sim {
namespace {

// A box given by an origin corner and three orthogonal edges (a right-handed frame).
void appendOrientedBox(SceneMesh& mesh, const Eigen::Vector3d& o, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b, const Eigen::Vector3d& c, SurfaceClass s) {
  // Each face: corner, edgeU, edgeV with edgeU x edgeV pointing out of the box.
  mesh.quads.push_back({o, b, a, s});          // -c face
  mesh.quads.push_back({o + c, a, b, s});      // +c face
  mesh.quads.push_back({o, a, c, s});          // -b face
  mesh.quads.push_back({o + b, c, a, s});      // +b face
  mesh.quads.push_back({o, c, b, s});          // -a face
  mesh.quads.push_back({o + a, b, c, s});      // +a face
}

struct WallFrame {
  Eigen::Vector3d origin;  // start of the wall's -normal face at floor level
  Eigen::Vector3d along;   // unit, from -> to
  Eigen::Vector3d across;  // unit, normal to the wall in the floor plane
  double thickness;
};

// The box of the wall between `s0`..`s1` along it, `z0`..`z1` above the floor, occupying
// the thickness band [d0, d1] (0 = -normal face, thickness = +normal face).
void appendWallPiece(SceneMesh& mesh, const WallFrame& f, double s0, double s1, double z0,
                     double z1, double d0, double d1, SurfaceClass s) {
  if (s1 - s0 < 1e-6 || z1 - z0 < 1e-6) return;
  const Eigen::Vector3d o = f.origin + f.along * s0 + f.across * d0 + Eigen::Vector3d::UnitZ() * z0;
  appendOrientedBox(mesh, o, f.along * (s1 - s0), f.across * (d1 - d0),
                    Eigen::Vector3d::UnitZ() * (z1 - z0), s);
}

void appendWall(SceneMesh& mesh, const Wall& w, double floorZ, double height) {
  const Eigen::Vector2d d = w.to - w.from;
  const double length = d.norm();
  const Eigen::Vector2d u = d / length;
  const Eigen::Vector2d n(-u.y(), u.x());
  WallFrame f;
  f.along = {u.x(), u.y(), 0};
  f.across = {n.x(), n.y(), 0};
  f.thickness = w.thickness;
  f.origin = Eigen::Vector3d(w.from.x(), w.from.y(), floorZ) - f.across * (w.thickness / 2);
  const double t = w.thickness;
  double cursor = 0.0;
  for (const auto& o : w.openings) {
    appendWallPiece(mesh, f, cursor, o.start, 0, height, 0, t, w.surface);
    const double end = o.start + o.width;
    appendWallPiece(mesh, f, o.start, end, 0, o.sill, 0, t, w.surface);
    appendWallPiece(mesh, f, o.start, end, std::min(o.head, height), height, 0, t, w.surface);
    const double top = std::min(o.head, height);
    if (o.kind == Opening::Kind::Door) {
      // A closed leaf, 4 cm thick, set back to the wall's -normal side.
      appendWallPiece(mesh, f, o.start, end, o.sill, top, 0.01, 0.05, SurfaceClass::Door);
    } else if (o.kind == Opening::Kind::Window) {
      appendWallPiece(mesh, f, o.start, end, o.sill, top, t / 2 - 0.005, t / 2 + 0.005,
                      SurfaceClass::Window);
    }
    cursor = end;
  }
  appendWallPiece(mesh, f, cursor, length, 0, height, 0, t, w.surface);
}

}  // namespace

std::size_t SceneMesh::triangleCount() const {
  std::size_t n = 0;
  for (const auto& q : quads) n += q.triangle ? 1 : 2;
  return n;
}

double SceneMesh::area() const {
  double a = 0;
  for (const auto& q : quads) a += q.area();
  return a;
}

void appendBox(SceneMesh& mesh, const Eigen::Vector3d& min, const Eigen::Vector3d& max,
               SurfaceClass surface) {
  const Eigen::Vector3d e = max - min;
  appendOrientedBox(mesh, min, Eigen::Vector3d(e.x(), 0, 0), Eigen::Vector3d(0, e.y(), 0),
                    Eigen::Vector3d(0, 0, e.z()), surface);
}

SceneMesh buildSceneMesh(const Scene& scene) {
  if (scene.surfaces) return *scene.surfaces;
  SceneMesh mesh;
  const auto fp = scene.footprint();
  const double z0 = scene.floorZ;
  const double z1 = scene.floorZ + scene.ceilingHeight;
  appendBox(mesh, {fp.min().x(), fp.min().y(), z0 - scene.slabThickness},
            {fp.max().x(), fp.max().y(), z0}, SurfaceClass::Floor);
  appendBox(mesh, {fp.min().x(), fp.min().y(), z1},
            {fp.max().x(), fp.max().y(), z1 + scene.slabThickness}, SurfaceClass::Ceiling);
  for (const auto& w : scene.walls) appendWall(mesh, w, z0, scene.ceilingHeight);
  for (const auto& b : scene.blocks) appendBox(mesh, b.min, b.max, b.surface);
  return mesh;
}

}  // namespace traverse::sim
