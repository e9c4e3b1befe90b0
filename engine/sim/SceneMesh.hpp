#pragma once
// A scene as surfaces: every wall piece, slab, block, door leaf and window pane is a box,
// and every box face a labelled rectangle (quad). Ray casting uses the quads' triangles
// (two per quad: triangles 2k and 2k+1 belong to quad k); the reference cloud samples the
// quads on a grid.
//
// Walls are cut into boxes around their openings: full-height pieces between openings, and
// below the sill / above the head of each opening. Faces hidden inside other boxes are kept
// (rays never reach them; the reference cloud drops them by a visibility test).
#include <Eigen/Core>
#include <vector>

#include "sim/Scene.hpp"

namespace traverse::sim {

struct Quad {
  Eigen::Vector3d corner;  // [m] world
  Eigen::Vector3d edgeU;   // [m] one side
  Eigen::Vector3d edgeV;   // [m] the adjacent side
  SurfaceClass surface = SurfaceClass::Unknown;
  Eigen::Vector3d normal() const { return edgeU.cross(edgeV).normalized(); }
  double area() const { return edgeU.cross(edgeV).norm(); }
};

struct SceneMesh {
  std::vector<Quad> quads;

  std::size_t triangleCount() const { return quads.size() * 2; }
  SurfaceClass surfaceOfTriangle(unsigned primitive) const { return quads[primitive / 2].surface; }
  double area() const;  // [m^2] of every face, hidden ones included
};

SceneMesh buildSceneMesh(const Scene& scene);

// The six faces of an axis-aligned box, outward normals.
void appendBox(SceneMesh& mesh, const Eigen::Vector3d& min, const Eigen::Vector3d& max,
               SurfaceClass surface);

}  // namespace traverse::sim
