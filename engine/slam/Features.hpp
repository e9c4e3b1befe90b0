#pragma once
// Step 1 features of one VLP-16 sweep (seed 000 section 2.1): a curvature analysis along
// each ring picks candidates, PCA normals on the sweep's neighbourhood classify them:
//   planar  — low curvature, and at least `planarNeighbours` neighbours share its PCA plane
//             when the sweep has enough neighbours around it (far floor and ceiling points
//             only have their own ring: they keep a zero normal and the map's plane decides);
//   angular — high curvature (corners, columns, door jambs) whose neighbourhood is not one
//             plane; they carry no normal and are matched point to point.
// Everything is in the sensor frame of the raw sweep (before deskew); times are kept.
#include "core/PointCloud.hpp"
#include "slam/VoxelMap.hpp"

namespace traverse::slam {

struct FeatureSettings {
  double minRange = 0.8, maxRange = 60.0;  // [m]
  int halfWindow = 5;                       // points each side along the ring
  double planarCurvature = 0.02;
  double angularCurvature = 0.15;
  int planarNeighbours = 20;
  int perSector = 12;                       // planar features per ring and sector (6 sectors)
  double normalRadius = 0.8;                // [m]
  double denseVoxel = 0.1;                  // [m]
};

struct SweepFeatures {
  SweepPoints planar;   // with normals where the sweep defines one
  SweepPoints angular;  // zero normals
  SweepPoints dense;    // every kept point, voxel-downsampled (times kept, no normals)
};

// `sweep` needs the ring and time fields (a velodyne PointCloud2).
SweepFeatures extractFeatures(const PointCloud& sweep, const FeatureSettings& settings);

// PCA normals of `queries` from the neighbours in `support` within `radius`. A query gets
// a zero normal unless at least `minInliers` neighbours lie within 3 cm of its plane and
// the plane is well defined (the neighbourhood is not a line).
std::vector<Eigen::Vector3f> estimateNormals(const std::vector<Eigen::Vector3f>& queries,
                                             const std::vector<Eigen::Vector3f>& support,
                                             double radius, int minInliers);

}  // namespace traverse::slam
