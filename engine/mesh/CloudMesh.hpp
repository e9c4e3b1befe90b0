#pragma once
// A triangle mesh of a measured cloud (issue 14 item 5, the cloud itself): the cloud thinned
// to one point per voxel (filters::voxelFilter, centroids), meshed by CGAL's advancing front
// surface reconstruction (it interpolates the points and leaves open what was not measured:
// doorways, windows and unseen parts stay holes; no normals needed), then decimated by edge
// collapse to about `targetFaces`. The front never takes a triangle with an edge over
// `maxEdge`: left to itself it spans planar gaps (a doorway is flat) with large triangles.
//
// Frame: the cloud's world frame (origin added), metres. Deterministic; single-threaded.
// Cost: the reconstruction is O(n log n) in the thinned points (seconds for 10^5), the
// decimation O(f log f).
#include <cstddef>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"

namespace traverse::mesh {

struct CloudMeshSettings {
  double voxel = 0.05;          // [m] > 0, one point per cell before meshing (0: every point)
  double maxEdge = 0.2;         // [m] > 0, no triangle edge longer (before decimation): gaps
                                // in the cloud wider than this stay holes
  std::size_t targetFaces = 0;  // triangles after decimation; 0: not decimated
  double radiusRatioBound = 5;  // > 0, AFSR: facets with a larger radius ratio are skipped
  double beta = 0.52;           // (0, pi/2) [rad], AFSR: the sliver angle
  Status validate() const;
};

struct CloudMeshResult {
  TriangleMesh mesh;              // world frame
  std::size_t points = 0;         // meshed (after thinning)
  std::size_t reconstructed = 0;  // triangles before decimation
};

// An Invalid error for bad settings or a cloud of fewer than 4 points.
Result<CloudMeshResult> meshCloud(const PointCloud& cloud, const CloudMeshSettings& settings = {},
                                  const Progress& progress = Progress::none());

}  // namespace traverse::mesh
