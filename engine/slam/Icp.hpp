#pragma once
// Registration of a sweep against a VoxelMap by Gauss-Newton on SE(3).
//
// Each source point is paired with its nearest map point within `maxCorrespondence`. When
// the map point has a normal the residual is point-to-plane (n . (T p - q)), otherwise
// point-to-point with weight `pointWeight`. A Geman-McClure kernel of scale `kernel`
// down-weights outliers. The source is in the sensor frame, the result is T_map_sensor.
#include <Eigen/Geometry>

#include "slam/VoxelMap.hpp"

namespace traverse::slam {

struct IcpSettings {
  int maxIterations = 20;
  double maxCorrespondence = 0.5;  // [m]
  double kernel = 0.1;             // [m]
  double pointWeight = 0.3;        // weight of point-to-point residuals against planar ones
  // [m] point-to-point pairs farther apart are not used: where the map has no plane, the
  // nearest point of a sparse ring pattern is rarely the same surface point.
  double pointGate = 0.2;
  double convergence = 1e-4;       // [m or rad] of the last update
  // Translation directions whose share of the planar matches' n n^T (an eigenvalue of their
  // mean) is below this are not updated: along a featureless corridor the pose keeps the
  // initial guess (the motion prediction) there instead of sliding. 0 solves every axis.
  double minConstraint = 0.0;
  int threads = 2;
};

struct IcpResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_map_sensor
  int iterations = 0;
  std::size_t correspondences = 0;  // at the last iteration
  double rmse = 0.0;        // [m] of the point-to-plane residuals (point-to-point if none)
  double fitness = 0.0;     // share of source points matched within maxCorrespondence
  // Smallest eigenvalue of the translation block of the point-to-plane Hessian (sum of
  // n n^T) divided by the planar matches: ~1/3 when planes face every direction, -> 0
  // along an unconstrained axis (a featureless corridor's length).
  double constraint = 0.0;
  int degenerateAxes = 0;   // translation directions held at the initial guess (last solve)
  Eigen::Vector3d weakAxis = Eigen::Vector3d::Zero();  // least constrained direction (map)
};

IcpResult registerToMap(const SweepPoints& source, const VoxelMap& map,
                        const Eigen::Isometry3d& initial, const IcpSettings& settings);

// exp of a twist (translation, rotation vector) as an isometry.
Eigen::Isometry3d expTwist(const Eigen::Matrix<double, 6, 1>& twist);

}  // namespace traverse::slam
