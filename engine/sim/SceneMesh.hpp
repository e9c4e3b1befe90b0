#pragma once
// A scene as surfaces: every wall piece, slab, block, door leaf and window pane is a box,
// and every box face a labelled rectangle (quad). A design model (ModelScene.hpp) is one
// face per triangle instead (`triangle`: only the half corner, corner + edgeU, corner +
// edgeV). Ray casting uses the faces' triangles (two per rectangle, one per triangle; a hit
// names its face); the reference cloud samples the faces on a grid.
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
  bool triangle = false;  // the face is the triangle (corner, +edgeU, +edgeV), not the rectangle
  bool twoSided = false;  // seen from either side (a design model's faces, whose orientation
                          // a foreign file does not promise); else from the normal's side only
  Eigen::Vector3d normal() const { return edgeU.cross(edgeV).normalized(); }
  double area() const { return edgeU.cross(edgeV).norm() * (triangle ? 0.5 : 1.0); }
};

struct SceneMesh {
  std::vector<Quad> quads;

  std::size_t triangleCount() const;
  SurfaceClass surfaceOfFace(unsigned face) const { return quads[face].surface; }
  double area() const;  // [m^2] of every face, hidden ones included
};

// The scene's surfaces: a design model's own (scene.surfaces) when it has them, else its
// slabs, walls with their openings, and blocks.
SceneMesh buildSceneMesh(const Scene& scene);

// The six faces of an axis-aligned box, outward normals.
void appendBox(SceneMesh& mesh, const Eigen::Vector3d& min, const Eigen::Vector3d& max,
               SurfaceClass surface);

}  // namespace traverse::sim
