// traverse classify IN --out OUT [--model M] [--smooth M] [--threads N]
// traverse classify IN --model M --evaluate [--out OUT] [--smooth M] [--threads N]
// traverse classify --train LABELLED --save M [--voxel M] [--scales N] [--trees N]
//                   [--depth N] [--per-class N] [--jitter M]
#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>

#include "classify/Classifier.hpp"
#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "io/cloud/CloudFile.hpp"
#include "labels/LabelScore.hpp"
#include "sim/Simulator.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "classify";
constexpr const char* kDefaultScene = "lab-13m";

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --FLAG as a whole number in [lo, hi] into `value` (kept when absent).
bool wholeOption(const Args& args, const std::string& flag, int& value, int lo, int hi,
                 Context& ctx) {
  double v = value;
  if (!numberOption(args, flag, v, ctx, kName)) return false;
  if (v != std::floor(v) || v < lo || v > hi) {
    fail(ctx, kName,
         "--" + flag + " must be a whole number from " + std::to_string(lo) + " to " +
             std::to_string(hi),
         kExitUsage);
    return false;
  }
  value = static_cast<int>(v);
  return true;
}

bool readTrainSettings(const Args& args, Context& ctx, classify::TrainSettings& s) {
  int perClass = static_cast<int>(s.maxPerClass);
  if (!numberOption(args, "voxel", s.features.voxelSize, ctx, kName) ||
      !numberOption(args, "jitter", s.jitter, ctx, kName) ||
      !wholeOption(args, "scales", s.features.scales, 1, 8, ctx) ||
      !wholeOption(args, "trees", s.trees, 1, 500, ctx) ||
      !wholeOption(args, "depth", s.maxDepth, 1, 60, ctx) ||
      !wholeOption(args, "per-class", perClass, 10, 10000000, ctx)) {
    return false;
  }
  s.maxPerClass = static_cast<std::size_t>(perClass);
  return true;
}

bool readPredictSettings(const Args& args, Context& ctx, classify::PredictSettings& s) {
  return numberOption(args, "smooth", s.smoothRadius, ctx, kName) &&
         wholeOption(args, "threads", s.threads, 1, 64, ctx);
}

void printModel(const classify::Model& m, std::ostream& out) {
  out << "model: " << m.classes.size() << " classes (";
  for (std::size_t k = 0; k < m.classes.size(); ++k) {
    out << (k ? ", " : "") << classify::className(m.classes[k]) << ' ' << m.trainedOn[k];
  }
  out << " training points), " << m.featureCount << " features (" << m.features.scales
      << " scales from " << m.features.voxelSize << " m)\n";
}

int runTrain(const Args& args, Context& ctx) {
  if (!args.positional().empty()) {
    return fail(ctx, kName, "--train takes no IN cloud (give the labelled cloud to --train)",
                kExitUsage);
  }
  const auto save = args.value("save");
  if (!save) return fail(ctx, kName, "give --save MODEL to keep the trained model", kExitUsage);
  classify::TrainSettings s;
  if (!readTrainSettings(args, ctx, s)) return kExitUsage;
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  const std::string path = *args.value("train");
  auto cloud = readInputCloud(path, "to train on", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  if (!cloud->has(kLabel)) return fail(ctx, kName, path + " has no label field to train on");
  const auto t0 = std::chrono::steady_clock::now();
  auto model = classify::train(*cloud, s, ctx.progress);
  if (!model) return fail(ctx, kName, path + ": " + model.error().message);
  if (auto st = classify::saveModel(*save, *model); !st) {
    return fail(ctx, kName, st.error().message);
  }
  printModel(*model, ctx.out);
  ctx.out << "trained on " << path << " (" << cloud->size() << " points) in " << std::fixed
          << std::setprecision(1) << secondsSince(t0) << " s; saved " << *save << '\n'
          << std::defaultfloat;
  return kExitOk;
}

// Without --model: the default model, trained here on the simulator's reference of
// kDefaultScene (its empty building as the backpack sees it).
Result<classify::Model> defaultModel(Context& ctx) {
  auto scene = sim::loadScene(kDefaultScene);
  if (!scene) return scene.error();
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.cameras.enabled = false;
  s.people = false;
  auto session = sim::Session::create(*scene, s);
  if (!session) return session.error();
  auto reference = (*session)->referenceCloud(ctx.progress.child(0.0, 0.3));
  if (!reference) return reference.error();
  ctx.err << "traverse classify: no --model: training the default model on the simulated "
          << kDefaultScene << " reference (" << reference->size() << " points)\n";
  return classify::train(*reference, {}, ctx.progress.child(0.3, 0.6));
}

void printScore(const labels::CodeScore& s, std::ostream& out) {
  out << "IoU per class (" << s.scored << " points scored, " << s.unknown
      << " without a truth class)\n"
      << std::fixed << std::setprecision(3);
  for (const auto& c : s.classes) {
    out << "  " << std::left << std::setw(8) << classify::className(std::uint16_t(c.label))
        << std::right << ' ';
    if (c.present) {
      out << c.iou;
    } else {
      out << "  -  ";  // not in the truth
    }
    out << "  (TP " << c.truePositive << ", FP " << c.falsePositive << ", FN " << c.falseNegative
        << ")\n";
  }
  out << "  mean IoU " << s.meanIou << ", accuracy " << s.accuracy << '\n' << std::defaultfloat;
  out << "  not learned (no simulated truth): beam, board; table, chair, bookcase are clutter\n";
}

int runPredict(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, kName, "give one cloud IN", kExitUsage);
  const bool evaluate = args.has("evaluate");
  const auto out = args.value("out");
  if (!out && !evaluate) return fail(ctx, kName, "give --out OUT (or --evaluate)", kExitUsage);
  if (args.has("save") || args.has("trees") || args.has("depth") || args.has("per-class") ||
      args.has("voxel") || args.has("scales") || args.has("jitter")) {
    return fail(ctx, kName, "--save, --voxel, --scales, --trees, --depth, --per-class and "
                "--jitter go with --train", kExitUsage);
  }
  classify::PredictSettings ps;
  if (!readPredictSettings(args, ctx, ps)) return kExitUsage;
  if (auto st = ps.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  const std::string in = args.positional()[0];
  auto cloud = readInputCloud(in, "to classify", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  if (evaluate && !cloud->has(kLabel)) {
    return fail(ctx, kName, in + " has no label field to evaluate against");
  }
  auto model = args.has("model") ? classify::loadModel(*args.value("model")) : defaultModel(ctx);
  if (!model) return fail(ctx, kName, model.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  auto p = classify::predict(*model, cloud->positions, ps, ctx.progress);
  if (!p) return fail(ctx, kName, in + ": " + p.error().message);
  const double seconds = secondsSince(t0);
  std::vector<std::uint16_t> truth;
  if (evaluate) {
    truth.resize(cloud->size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      truth[i] = classify::classOfSurface(cloud->label[i]);
    }
  }
  if (out) {
    PointCloud labelled = std::move(*cloud);
    labelled.setFields(labelled.fields() | kLabel);
    labelled.label = p->label;
    if (auto st = writeCloudFile(*out, labelled, {}, ctx.progress); !st) {
      return fail(ctx, kName, st.error().message);
    }
  }
  ctx.out << "classes:";
  for (std::size_t k = 0; k < model->classes.size(); ++k) {
    ctx.out << (k ? ", " : " ") << p->counts[k] << ' ' << classify::className(model->classes[k]);
  }
  ctx.out << " (" << p->label.size() << " points in " << std::fixed << std::setprecision(1)
          << seconds << " s)\n" << std::defaultfloat;
  if (!evaluate) return kExitOk;
  std::vector<std::uint16_t> codes;
  for (const auto c : classify::kClasses) codes.push_back(std::uint16_t(c));
  auto score = labels::scoreCodes(truth, p->label, codes);
  if (!score) return fail(ctx, kName, in + ": " + score.error().message);
  printScore(*score, ctx.out);
  return kExitOk;
}

int runClassify(const Args& args, Context& ctx) {
  return args.has("train") ? runTrain(args, ctx) : runPredict(args, ctx);
}

}  // namespace

std::vector<Command> classifyCommands() {
  Command c;
  c.name = kName;
  c.summary = "learned semantic classes per point (random forest): train, apply, evaluate";
  c.help =
      "Usage: traverse classify IN --out OUT [--model M] [--smooth M] [--threads N]\n"
      "       traverse classify IN --model M --evaluate [--out OUT] [--smooth M]\n"
      "       traverse classify --train LABELLED --save M [--voxel M] [--scales N]\n"
      "                         [--trees N] [--depth N] [--per-class N] [--jitter M]\n\n"
      "Labels every point of a levelled (z up) cloud or SLAM result folder IN with a class\n"
      "learned by a random forest over geometric features (CGAL Classification): 1 floor,\n"
      "2 ceiling, 3 wall, 4 column, 5 door, 6 window, 8 clutter (PLY `label`, LAS\n"
      "classification; the simulator's codes). Seed 002's beam and board have no simulated\n"
      "truth; its table, chair and bookcase are clutter. Method: docs/classify.md.\n\n"
      "  --out OUT        IN with a label per point\n"
      "  --model M        a model file from --train (default: a model trained on the spot on\n"
      "                   the simulated lab-13m reference)\n"
      "  --evaluate       IN is labelled (the simulator's gt_cloud.ply codes): print the IoU\n"
      "                   per class and the mean IoU\n"
      "  --smooth M       average the class probabilities over this radius [m] (default 0)\n"
      "  --threads N      prediction workers (default 2; the labels do not depend on it)\n"
      "  --train L        train on the labelled cloud L (a gt_cloud.ply) ...\n"
      "  --save M         ... and write the model to M\n"
      "  --voxel M        the finest feature scale [m] (default 0.05)\n"
      "  --scales N       feature scales, each twice the last (default 4)\n"
      "  --trees N        trees in the forest (default 25)\n"
      "  --depth N        their greatest depth (default 20)\n"
      "  --per-class N    training points per class at most (default 20000)\n"
      "  --jitter M       noise added to the training points [m] (default 0.015; 0 for a\n"
      "                   model of noise-free clouds only)\n";
  c.flags.options = {"out",   "model",  "smooth", "threads", "train",    "save",
                     "voxel", "scales", "trees",  "depth",   "per-class", "jitter"};
  c.flags.switches = {"evaluate"};
  c.run = runClassify;
  return {c};
}

}  // namespace traverse::cli
