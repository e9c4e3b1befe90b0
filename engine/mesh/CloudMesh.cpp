#include "mesh/CloudMesh.hpp"

#include "filters/CloudFilters.hpp"
#include "mesh/internal/Reconstruct.hpp"

namespace traverse::mesh {

Status CloudMeshSettings::validate() const {
  if (!(voxel >= 0)) return Error::invalid("the meshing voxel must be 0 or more metres");
  if (!(maxEdge > 0)) return Error::invalid("the longest triangle edge must be above 0 m");
  if (!(radiusRatioBound > 0)) return Error::invalid("the radius ratio bound must be above 0");
  if (!(beta > 0 && beta < 1.5707963)) return Error::invalid("beta must be within (0, pi/2)");
  return {};
}

Result<CloudMeshResult> meshCloud(const PointCloud& cloud, const CloudMeshSettings& s,
                                  const Progress& progress) {
  TRAVERSE_TRY(s.validate());
  const PointCloud thin = s.voxel > 0 ? filters::voxelFilter(cloud, s.voxel) : cloud;
  if (thin.positions.size() < 4) return Error::invalid("the cloud has too few points to mesh");
  std::vector<Eigen::Vector3d> points;
  points.reserve(thin.positions.size());
  for (const auto& p : thin.positions) points.push_back(p.cast<double>() + thin.origin);
  if (progress.cancelled()) return Error::cancelled();
  CloudMeshResult r;
  r.points = points.size();
  r.mesh = internal::advancingFront(points, s.maxEdge, s.radiusRatioBound, s.beta);
  r.reconstructed = r.mesh.triangles.size();
  if (progress.cancelled()) return Error::cancelled();
  r.mesh = internal::decimated(r.mesh, s.targetFaces);
  r.mesh.name = "Cloud";
  return r;
}

}  // namespace traverse::mesh
