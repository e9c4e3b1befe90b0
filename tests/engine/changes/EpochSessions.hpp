#pragma once
// seminar-epochs' two epochs as an operator gets them: simulated with the backpack
// (SimSessions, with the reference cloud) and run through the SLAM post-process. The SLAM
// results are cached beside the sessions (<work>/changes-slam/<session>), made once per
// simulator build; several test processes may ask at once (each builds its own folder, the
// first rename wins).
#include <string>

#include "sim/Simulator.hpp"

namespace traverse::test {

struct EpochSession {
  std::string session;  // simulator output: recording.bag, truth.json, gt_cloud.ply, ...
  std::string slam;     // SLAM output: cloud.ply, posetree.json, trajectory.tum, ...
};

// Fails the calling test (ADD_FAILURE) when the simulation or the SLAM fails.
EpochSession seminarEpoch(int epoch);

// Any scene and settings, the same way (the SLAM with its defaults).
EpochSession slamSession(const std::string& scene, const sim::SimulationSettings& settings);

}  // namespace traverse::test
