#pragma once
// Registration of epoch B to epoch A on what both share: the one place change detection
// registers. Today it runs engine/slam's point-to-plane ICP (registerToMap, Geman-McClure
// kernel) of B's thinned points against a VoxelMap of A, in two stages (0.5 m then 0.15 m
// correspondence gate, kernel 5 cm) so changed parts (added furniture, an opened door) do not
// pull. When engine/compare's registerClouds lands on main, only registerEpochs changes.
//
// Deterministic for equal inputs and thread count; cost O(iterations x B's thinned points).
#include <Eigen/Geometry>

#include "changes/Epoch.hpp"

namespace traverse::changes {

struct RegistrationSettings {
  double thinning = 0.10;        // [m] B is thinned to one point per cell of this size
  double mapVoxel = 0.20;        // [m] cell of A's voxel map (planes fitted per cell)
  double coarseGate = 0.5;       // [m] correspondence gate of the first stage
  double fineGate = 0.15;        // [m] of the second stage
  double kernel = 0.05;          // [m] Geman-McClure scale
  int iterations = 30;           // per stage
  double minFitness = 0.3;       // share of B matched within the fine gate, else a failure
  int threads = 2;
  Status validate() const;
};

struct Registration {
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // maps B's frame into A's
  double rmse = 0.0;     // [m] point-to-plane residuals of B's points within 2 kernels of A
  double fitness = 0.0;  // share of B's thinned points matched within the fine gate
};

// `initial`: a coarse T_a_b (identity when both epochs started at the same place, as the
// SLAM's map frame is the first pose levelled). Errors: bad settings, too little overlap.
Result<Registration> registerEpochs(const Epoch& a, const Epoch& b,
                                    const Eigen::Isometry3d& initial,
                                    const RegistrationSettings& settings = {},
                                    const Progress& progress = Progress::none());

}  // namespace traverse::changes
