#pragma once
// Watertight solids for 3-D printing (seed 003 Fig 20), on CGAL (its templates stay in
// Watertight.cpp): a triangle soup wrapped into one closed, 2-manifold, self-intersection
// free surface by CGAL's 3D alpha wrapping, and the checks a slicer needs.
//
// Units are the caller's (a print's millimetres). Deterministic; single-threaded. Cost: the
// wrap grows with the surface's area / alpha^2 (seconds for a building at 1:100, alpha 1 mm,
// see docs/mesh.md); the checks are O(n log n).
#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"

namespace traverse::mesh {

struct SolidCheck {
  bool closed = false;         // CGAL::is_closed: no border edge
  bool selfIntersects = true;  // Polygon_mesh_processing::does_self_intersect
  bool boundsVolume = false;   // Polygon_mesh_processing::does_bound_a_volume
  bool manifold = false;       // every triangle could be added to a halfedge mesh
  bool ok() const { return manifold && closed && !selfIntersects && boundsVolume; }
};

// The checks of `m` (vertices shared by index; weld a mesh read from STL first).
// does_bound_a_volume needs a closed surface free of self-intersections: it is false when
// either fails.
SolidCheck checkSolid(const TriangleMesh& m);

struct WrapSettings {
  double alpha = 1.0;   // [caller's unit] > 0, the ball that carves the outside: cavities and
                        // holes narrower than about alpha are filled
  double offset = 0.1;  // [caller's unit] > 0, the wrap's distance outside the input
};

// The alpha wrap of the triangle soup `soup` (its triangles may overlap, intersect or
// leave gaps narrower than alpha): one closed surface containing it, at most `offset` away.
// An Invalid error for bad settings or an empty soup.
Result<TriangleMesh> alphaWrap(const TriangleMesh& soup, const WrapSettings& settings = {});

}  // namespace traverse::mesh
