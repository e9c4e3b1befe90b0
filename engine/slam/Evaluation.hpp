#pragma once
// Trajectory accuracy: rigid alignment (Horn/Umeyama without scale) and the absolute
// trajectory error, as benchmarks and tests measure SLAM against simulated ground truth.
#include <Eigen/Geometry>
#include <vector>

#include "core/Result.hpp"
#include "core/Trajectory.hpp"

namespace traverse::slam {

// The rotation + translation T minimising sum |T a_i - b_i|^2 (least squares, SVD of the
// cross-covariance; reflections excluded). Needs >= 3 non-collinear pairs.
Result<Eigen::Isometry3d> alignRigid(const std::vector<Eigen::Vector3d>& a,
                                     const std::vector<Eigen::Vector3d>& b);

struct AteResult {
  Eigen::Isometry3d T_truth_estimate = Eigen::Isometry3d::Identity();
  double rmse = 0.0;  // [m] of the aligned position errors
  double max = 0.0;   // [m]
  std::size_t pairs = 0;
};

// Pairs every estimated pose with the truth interpolated at its time (poses outside the
// truth's time span are skipped), aligns rigidly and measures the position errors.
Result<AteResult> absoluteTrajectoryError(const Trajectory& estimate, const Trajectory& truth);

}  // namespace traverse::slam
