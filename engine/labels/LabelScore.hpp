#pragma once
// Scoring labels against a labelled reference (the simulator's gt_cloud.ply): the
// reference's labels moved onto the surveyed points by nearest neighbour, then the
// intersection over union per label, IoU = TP / (TP + FP + FN).
//
// The reference's codes are the simulator's SurfaceClass (sim/Scene.hpp); labelOfSurface maps
// them onto what labelPoints tells apart: floor, ceiling, wall and pillar as they are; doors,
// windows and glass walls are wall (they close the wall's face); furniture and people are
// clutter; anything else unknown.
//
// Units: metres. Both clouds in the same world frame (their origins are honoured).
// Deterministic, single-threaded, O(n log n).
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "labels/PointLabels.hpp"

namespace traverse::labels {

Label labelOfSurface(std::uint16_t surfaceClass);

struct Transferred {
  std::vector<std::uint16_t> truth;  // per point of the cloud: a Label code, Unknown if none
  std::size_t unknown = 0;  // points with no reference point within maxDistance (or Unknown)
};

// Error::invalid when the reference has no points or no label field, or maxDistance <= 0.
Result<Transferred> transferLabels(const PointCloud& reference, const PointCloud& cloud,
                                   double maxDistance);

// The same with another mapping of the reference's SurfaceClass codes (engine/classify's
// classes); `codeOf` returns 0 (unknown) for a code it leaves out.
Result<Transferred> transferLabels(const PointCloud& reference, const PointCloud& cloud,
                                   double maxDistance,
                                   const std::function<std::uint16_t(std::uint16_t)>& codeOf);

struct ClassScore {
  Label label = Label::Unknown;
  std::size_t truePositive = 0, falsePositive = 0, falseNegative = 0;
  double iou = 0.0;      // TP / (TP + FP + FN); 0 when the label is nowhere
  bool present = false;  // in the truth (a label only given wrongly has IoU 0, not counted
                         // in the mean: its false positives are the truth classes' misses)
};

struct LabelScore {
  std::array<ClassScore, kLabels.size()> classes;  // kLabels' order
  double meanIou = 0.0;                            // over the classes present in the truth
  std::size_t scored = 0;                          // points with a known truth
  std::size_t unknown = 0;                         // points left out (truth Unknown)
  double accuracy = 0.0;  // share of the scored points labelled as their truth
};

// `truth` and `label` per point, Label codes; points whose truth is Unknown are left out.
// Error::invalid when the two differ in length or nothing is scored.
Result<LabelScore> scoreLabels(const std::vector<std::uint16_t>& truth,
                               const std::vector<std::uint16_t>& label);

// The same over any list of codes (engine/classify's classes): ClassScore::label holds the
// code, classes[k] is codes[k]. A truth code not in `codes` is left out (unknown); a label
// not in `codes` is only a miss of the truth's class.
struct CodeScore {
  std::vector<ClassScore> classes;  // codes' order
  double meanIou = 0.0;             // over the classes present in the truth
  std::size_t scored = 0, unknown = 0;
  double accuracy = 0.0;
};
Result<CodeScore> scoreCodes(const std::vector<std::uint16_t>& truth,
                             const std::vector<std::uint16_t>& label,
                             const std::vector<std::uint16_t>& codes);

}  // namespace traverse::labels
