#pragma once
// Where the rover's vertical scanner extrinsics T_h_v (the vertical scanner's frame in the
// horizontal scanner's) come from, in this order (docs/rig.md):
//   1. config.rigPath (`--rig FILE`, the dialog's Rig File): a Traverse rig file; a missing,
//      malformed or incomplete file is an error.
//   2. the bag's /tf_static, then with /tf's transforms that never change (static frames
//      published on /tf): tf2_msgs/TFMessage or tf/tfMessage topics.
//   3. rig.json beside the bag; one that is not a Traverse rig (another schema, malformed,
//      without the scanners' frames) is a warning and ignored.
//   4. the seed-003 build's mount, (0.10, 0, -0.05) m, -90 deg about y (a warning says so).
// The frames are the scans' header frame_ids (a leading "/" dropped, as tf2 does); the chain
// between them goes through their common ancestor (both given under base_link, or one under
// the other). Not a public API.
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "io/messages/Messages.hpp"
#include "slam/SlamConfig.hpp"

namespace traverse::slam::rover::internal {

// One rigid link of a rig's frame tree: T_parent_child (translation [m], unit quaternion).
struct FrameLink {
  std::string parent, child;
  Eigen::Isometry3d parentFromChild = Eigen::Isometry3d::Identity();
};

// The static transforms of a bag, gathered while it is read.
class StaticTransforms {
 public:
  void add(const msg::TFMessage& message, bool fromTfStatic);
  bool empty() const { return static_.empty() && tf_.empty(); }
  const std::vector<FrameLink>& tfStatic() const { return static_; }
  std::vector<FrameLink> unchangingTf() const;  // /tf links seen with one value only

 private:
  struct Seen {
    FrameLink link;
    bool changed = false;
  };
  std::vector<FrameLink> static_;
  std::map<std::pair<std::string, std::string>, Seen> tf_;  // (parent, child)
};

struct ScannerFrames {
  std::string horizontal = "laser_horizontal", vertical = "laser_vertical";
};

struct Extrinsics {
  Eigen::Isometry3d horizontalFromVertical = Eigen::Isometry3d::Identity();
  std::string source;                 // "--rig PATH", "/tf_static in the bag", ...
  std::vector<std::string> warnings;  // also sent to Progress::warn
};

// A Traverse rig file's frames (Simulator.cpp rigJson, docs/rig.md); one-sentence errors
// naming the file.
Result<std::vector<FrameLink>> readRigFile(const std::string& path);

// T_from_to through the frame tree `links`; an error when no chain joins the two frames.
Result<Eigen::Isometry3d> chainBetween(const std::vector<FrameLink>& links, const std::string& from,
                                       const std::string& to);

// Steps 1-4 above. `explicitRig`: readRigFile(config.rigPath) when it is set.
Result<Extrinsics> chooseExtrinsics(const SlamConfig& config,
                                    const std::optional<std::vector<FrameLink>>& explicitRig,
                                    const ScannerFrames& frames, const StaticTransforms& tf,
                                    const Progress& progress);

}  // namespace traverse::slam::rover::internal
