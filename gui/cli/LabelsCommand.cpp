// traverse labels IN OUT [--truth REFERENCE [--register]] [--truth-distance M] [--threshold M]
//                 [--min-level-area M2] [--min-clear-height M] [--max-slab M]
//                 [--min-wall-height M] [--attach-distance M] [--threads N]
#include <iomanip>
#include <ostream>

#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "compare/CompareJson.hpp"  // moveCloud
#include "compare/Registration.hpp"
#include "io/cloud/CloudFile.hpp"
#include "labels/LabelScore.hpp"
#include "labels/PointLabels.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "labels";

bool readSettings(const Args& args, Context& ctx, labels::LabelSettings& s, double& truthDistance) {
  double threads = s.threads;
  if (!numberOption(args, "threshold", s.planes.threshold, ctx, kName) ||
      !numberOption(args, "min-level-area", s.minLevelArea, ctx, kName) ||
      !numberOption(args, "min-clear-height", s.minClearHeight, ctx, kName) ||
      !numberOption(args, "max-slab", s.maxSlabThickness, ctx, kName) ||
      !numberOption(args, "min-wall-height", s.minWallHeight, ctx, kName) ||
      !numberOption(args, "attach-distance", s.attachDistance, ctx, kName) ||
      !numberOption(args, "truth-distance", truthDistance, ctx, kName) ||
      !numberOption(args, "threads", threads, ctx, kName)) {
    return false;
  }
  s.threads = static_cast<int>(threads);
  return true;
}

void printCounts(const labels::LabelResult& r, std::ostream& out) {
  out << "labels:";
  for (std::size_t k = 0; k < labels::kLabels.size(); ++k) {
    out << (k ? ", " : " ") << r.counts[k] << ' ' << labels::labelName(labels::kLabels[k]);
  }
  out << " (" << r.label.size() << " points, " << r.planes.planes.size() << " planes)\n";
}

void printScore(const labels::LabelScore& s, std::ostream& out) {
  out << "IoU against the reference (" << s.scored << " points scored, " << s.unknown
      << " unknown: no reference point near)\n";
  out << std::fixed << std::setprecision(3);
  for (const auto& c : s.classes) {
    out << "  " << std::left << std::setw(8) << labels::labelName(c.label) << std::right << ' ';
    if (c.present) {
      out << c.iou;
    } else {
      out << "  -  ";  // not in the reference
    }
    out << "  (TP " << c.truePositive << ", FP " << c.falsePositive << ", FN " << c.falseNegative
        << ")\n";
  }
  out << "  mean IoU " << s.meanIou << ", accuracy " << s.accuracy << '\n' << std::defaultfloat;
}

int runLabels(const Args& args, Context& ctx) {
  if (args.positional().size() != 2) {
    return fail(ctx, kName, "give a cloud IN and an output cloud OUT", kExitUsage);
  }
  labels::LabelSettings s;
  double truthDistance = 0.05;
  if (!readSettings(args, ctx, s, truthDistance)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  if (!(truthDistance > 0)) return fail(ctx, kName, "--truth-distance must be > 0", kExitUsage);
  auto cloud = readInputCloud(args.positional()[0], "to label", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  PointCloud reference;
  if (const auto truth = args.value("truth")) {
    auto r = readCloudFile(*truth, ctx.progress);
    if (!r) return fail(ctx, kName, r.error().message);
    if (!r->has(kLabel)) return fail(ctx, kName, *truth + " has no label field to score against");
    reference = std::move(*r);
  }
  auto r = labels::labelPoints(cloud->positions, s, ctx.progress);
  if (!r) return fail(ctx, kName, r.error());
  PointCloud labelled = std::move(*cloud);
  labelled.setFields(labelled.fields() | kLabel);
  labelled.label = r->label;
  if (auto st = writeCloudFile(args.positional()[1], labelled, {}, ctx.progress); !st) {
    return fail(ctx, kName, st.error().message);
  }
  printCounts(*r, ctx.out);
  if (reference.empty()) return kExitOk;
  // --register: IN onto the reference first (a SLAM result is in its own levelled frame).
  PointCloud scored = std::move(labelled);  // written already
  if (args.has("register")) {
    auto reg =
        compare::registerClouds(reference, scored, compare::RegistrationSettings{}, ctx.progress);
    if (!reg) return fail(ctx, kName, "registration onto the reference: " + reg.error().message);
    compare::moveCloud(scored, reg->T_a_b);
    ctx.out << "registered onto the reference: rmse " << reg->rmse << " m, overlap " << reg->overlap
            << "\n";
  }
  auto moved = labels::transferLabels(reference, scored, truthDistance);
  if (!moved) return fail(ctx, kName, moved.error());
  auto score = labels::scoreLabels(moved->truth, r->label);
  if (!score) return fail(ctx, kName, score.error().message);
  printScore(*score, ctx.out);
  return kExitOk;
}

}  // namespace

std::vector<Command> labelsCommands() {
  Command c;
  c.name = kName;
  c.summary = "label every point floor, ceiling, wall, pillar or clutter";
  c.help =
      "Usage: traverse labels IN OUT [--truth REFERENCE [--register]] [--truth-distance M]\n"
      "                       [--threshold M] [--min-level-area M2] [--min-clear-height M]\n"
      "                       [--max-slab M] [--min-wall-height M] [--attach-distance M]\n"
      "                       [--threads N]\n\n"
      "IN is a levelled (z up) cloud or a SLAM result folder (its cloud.ply); OUT is IN with a\n"
      "label per point (PLY `label`, LAS classification): 1 floor, 2 ceiling, 3 wall,\n"
      "4 pillar, 8 clutter (the simulator's codes). Method: docs/labels.md.\n\n"
      "  --truth REF          a labelled reference in IN's frame (the simulator's gt_cloud.ply):\n"
      "                       prints the IoU per label\n"
      "  --register           first register IN onto REF (plane-based coarse alignment, then\n"
      "                       ICP): for a SLAM result of a simulated session\n"
      "  --truth-distance M   farther from every reference point is unknown [m] (default 0.05)\n"
      "  --threshold M        the planes' consensus band [m] (default 0.10)\n"
      "  --min-level-area M2  least area of a floor or ceiling plane [m2] (default 2)\n"
      "  --min-clear-height M least floor-to-ceiling height of a room [m] (default 1.8)\n"
      "  --max-slab M         most ceiling-to-floor-above of a slab [m] (default 0.6)\n"
      "  --min-wall-height M  a wall's least height with no ceiling above [m] (default 1.5)\n"
      "  --attach-distance M  off-plane points join a plane this close [m] (default 0.05)\n"
      "  --threads N          worker threads (default 2)\n";
  c.flags.options = {"truth",           "truth-distance",   "threshold",
                     "min-level-area",  "min-clear-height", "max-slab",
                     "min-wall-height", "attach-distance",  "threads"};
  c.flags.switches = {"register"};
  c.run = runLabels;
  return {c};
}

}  // namespace traverse::cli
