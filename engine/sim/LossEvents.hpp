#pragma once
// Events that make SLAM lose track, injected into a simulated session (`--loss`), and
// losses.json, the list a SLAM evaluation reads back.
//
//   occlusion  the lidar is covered (a hand, a jacket) for `duration` seconds: firings
//              return nothing, except a share that hits the cover at 0.40-0.50 m
//   spin       the operator turns on the spot-ish: one full extra turn about the vertical
//              at a plateau yaw rate of ~3.5 rad/s over `duration` (~2 s), on top of the walk
//   jump       the recording skips: no message of any sensor is written for `duration`
//              seconds while the platform keeps moving, so two consecutive sweeps are
//              1-2 m apart (`magnitude` is that offset)
// The ground truth (trajectory_gt.tum) includes the spin and is continuous over a jump.
// Every rig takes all three except static-pantilt, which takes only occlusion: it is moved
// into the station scanning at its placed time (a third into the scan, at most half of it).
// Event times are ROS times [s] on the bag's clock; placement is deterministic per seed.
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "core/Trajectory.hpp"

namespace traverse::sim {

enum class LossKind { Occlusion, Spin, Jump };

const char* lossKindName(LossKind kind);  // "occlusion", "spin", "jump"
// Parses "occlusion", "spin", "jump" or a comma-separated list of them ("spin,jump").
Result<std::vector<LossKind>> parseLossKinds(const std::string& text);

struct LossEvent {
  LossKind kind = LossKind::Occlusion;
  double time = 0.0;      // [s] ROS time the event starts
  double duration = 0.0;  // [s]
  double magnitude = 0.0; // occlusion: cover range [m]; spin: plateau yaw rate [rad/s];
                          // jump: distance between the sweeps around the gap [m]
  bool covers(double t) const { return t >= time && t < time + duration; }
};

struct LossSettings {
  std::vector<LossKind> kinds;     // empty: no loss
  double occlusionDuration = 3.0;  // [s]
  double occlusionReturn = 0.15;   // share of occluded firings that return from the cover
  double spinDuration = 2.0;       // [s] including 0.1 s ramps at both ends
  double jumpDistance = 1.5;       // [m] platform travel during the skipped span
  Status validate() const;
};

// Places one event per kind in the recording, in the order given, 2 s after its start at the
// earliest and 1 s before its end at the latest, with equal free gaps (>= 0.5 s, jittered
// by the seed) between them; an Invalid error when the recording is too short.
// A jump lasts until the platform has moved `jumpDistance` from where the gap starts.
Result<std::vector<LossEvent>> placeLosses(const LossSettings& settings,
                                           const Trajectory& world_from_sensor,
                                           std::uint64_t seed);

// Adds the spins to the trajectory (an extra world-yaw about the sensor's position).
Trajectory applySpins(const Trajectory& world_from_sensor, const std::vector<LossEvent>& events);

// True when t lies in a jump's skipped span (nothing is recorded then).
bool skipped(const std::vector<LossEvent>& events, double t);
// True when the lidar is covered at t.
bool occludedAt(const std::vector<LossEvent>& events, double t);

// losses.json: {"scene", "rig", "startTime", "events": [{"kind", "time", "duration",
// "offset" (time - startTime), "magnitude", "unit", "description"}]}.
std::string lossesJson(const std::string& scene, const std::string& rig, double startTime,
                       const std::vector<LossEvent>& events);

}  // namespace traverse::sim
