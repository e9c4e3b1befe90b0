// `traverse classify`, run in-process as a user calls it: a model trained on one simulated
// reference (--train/--save), applied to another scene's reference (--out: the same labels as
// the engine gives), evaluated there (--evaluate: the IoU table), and the exit codes and
// one-line errors of wrong flags and bad files.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <random>

#include "CliRun.hpp"
#include "SceneReference.hpp"
#include "TestData.hpp"
#include "classify/Classifier.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

using test::traverseCli;

struct Files {
  std::string train;     // lab-13m's labelled reference
  std::string test;      // corridor-room's labelled reference, with noise
  std::string unlabelled;
  std::string model;     // trained by the CLI from `train`
  std::string trainOut;  // what --train printed
};

// A small forest (5 trees, 3000 points per class) keeps the CLI test quick; the engine test
// measures the default one.
const Files& files() {
  static const Files files = [] {
    Files f;
    const std::string dir = test::processScratchDir("classify_cli");
    f.train = dir + "/lab.ply";
    f.test = dir + "/corridor-room.ply";
    f.unlabelled = dir + "/corridor-room-points.ply";
    f.model = dir + "/lab.model";
    EXPECT_TRUE(writeCloudFile(f.train, test::sceneReference("lab-13m").cloud).ok());
    // With 1.5 cm of Gaussian noise per coordinate (the simulated VLP-16's range noise):
    // what a sensor gives, and what the models are trained for (TrainSettings::jitter).
    PointCloud room = test::sceneReference("corridor-room").cloud;
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.f, 0.015f);
    for (auto& p : room.positions) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    EXPECT_TRUE(writeCloudFile(f.test, room).ok());
    room.setFields(room.fields() & ~std::uint32_t(kLabel));
    EXPECT_TRUE(writeCloudFile(f.unlabelled, room).ok());
    const auto r = traverseCli({"classify", "--train", f.train, "--save", f.model, "--trees", "5",
                                "--per-class", "3000"});
    EXPECT_EQ(r.code, 0) << r.err;
    f.trainOut = r.out;
    return f;
  }();
  return files;
}

double printedIou(const std::string& out, const std::string& name) {
  const std::string key = "\n  " + name + " ";
  const auto at = out.find(key);
  if (at == std::string::npos) return -1;
  return std::stod(out.substr(at + key.size()));
}

int lines(const std::string& text) { return int(std::count(text.begin(), text.end(), '\n')); }

TEST(ClassifyCli, TrainsSavesAppliesAndEvaluates) {
  const Files& f = files();
  std::cout << f.trainOut;
  EXPECT_NE(f.trainOut.find("saved"), std::string::npos) << f.trainOut;
  // One call writes the labels (replacing the truth's) and prints the IoU table.
  const std::string out = test::scratchDir() + "/classified.ply";
  const auto e =
      traverseCli({"classify", f.test, "--model", f.model, "--evaluate", "--out", out});
  ASSERT_EQ(e.code, 0) << e.err;
  std::cout << e.out;
  auto back = readCloudFile(out);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back->has(kLabel));
  auto model = classify::loadModel(f.model);
  ASSERT_TRUE(model.ok());
  auto engine = classify::predict(*model, back->positions);
  ASSERT_TRUE(engine.ok());
  EXPECT_EQ(back->label, engine->label);
  EXPECT_NE(e.out.find("mean IoU"), std::string::npos) << e.out;
  // corridor-room, held out, with the small forest: measured floor 0.967, ceiling 0.972,
  // wall 0.835, mean 0.604. A 5-tree forest's training is not bit-reproducible (CGAL's, see
  // docs/classify.md), so the bounds leave 0.06 (floor, ceiling), 0.085 (wall) and 0.06 (mean);
  // the 0.8 is asserted on the default model (ClassifyTest, ClassifySurvey).
  EXPECT_GT(printedIou(e.out, "floor"), 0.905) << e.out;
  EXPECT_GT(printedIou(e.out, "ceiling"), 0.91) << e.out;
  EXPECT_GT(printedIou(e.out, "wall"), 0.75) << e.out;
  const auto mean = e.out.find("mean IoU ");
  ASSERT_NE(mean, std::string::npos);
  EXPECT_GT(std::stod(e.out.substr(mean + 9)), 0.54) << e.out;
}

// Without --model the default model is trained on the spot on the simulated lab-13m
// reference (stderr says so). On every 10th point of the noisy corridor-room reference (a
// tenth of the training density): measured floor 0.957, ceiling 0.964, wall 0.848 (bounds
// 0.035 below).
TEST(ClassifyCli, DefaultModelIsTrainedOnTheSpot) {
  const Files& f = files();
  auto room = readCloudFile(f.test);
  ASSERT_TRUE(room.ok());
  std::vector<std::uint32_t> every10;
  for (std::uint32_t i = 0; i < room->size(); i += 10) every10.push_back(i);
  const std::string dir = test::scratchDir();
  const std::string in = dir + "/room10.ply";
  ASSERT_TRUE(writeCloudFile(in, selectPoints(*room, every10)).ok());
  const std::string out = dir + "/room10-classified.ply";
  const auto r = traverseCli({"classify", in, "--out", out, "--evaluate"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::cout << r.out;
  EXPECT_NE(r.err.find("training the default model"), std::string::npos) << r.err;
  EXPECT_GT(printedIou(r.out, "floor"), 0.92) << r.out;
  EXPECT_GT(printedIou(r.out, "ceiling"), 0.925) << r.out;
  EXPECT_GT(printedIou(r.out, "wall"), 0.81) << r.out;
  auto back = readCloudFile(out);
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back->has(kLabel));
}

TEST(ClassifyCli, HelpAndUsageErrors) {
  const auto help = traverseCli({"classify", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("Usage: traverse classify"), std::string::npos) << help.out;
  const Files& f = files();
  const std::string dir = test::scratchDir();
  const std::string out = dir + "/x.ply";
  const std::string m = dir + "/x.model";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"classify"},
           {"classify", f.test},
           {"classify", f.test, f.test, "--out", out},
           {"classify", f.test, "--out", out, "--model", f.model, "--smooth", "-1"},
           {"classify", f.test, "--out", out, "--model", f.model, "--smooth", "5"},
           {"classify", f.test, "--out", out, "--model", f.model, "--threads", "0"},
           {"classify", f.test, "--out", out, "--model", f.model, "--trees", "3"},
           {"classify", "--train", f.train},
           {"classify", "--train", f.train, "--save", m, "--trees", "0"},
           {"classify", "--train", f.train, "--save", m, "--trees", "2.5"},
           {"classify", "--train", f.train, "--save", m, "--voxel", "1e9"},
           {"classify", "--train", f.train, "--save", m, "--voxel", "abc"},
           {"classify", "--train", f.train, "--save", m, "--depth", "1000"},
           {"classify", f.test, "--no-such-flag"}}) {
    const auto r = traverseCli(args);
    EXPECT_EQ(r.code, 2) << args.back() << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  EXPECT_FALSE(std::ifstream(m).good());
}

TEST(ClassifyCli, BadFilesFail) {
  const Files& f = files();
  const std::string dir = test::scratchDir();
  const std::string out = dir + "/out.ply";
  PointCloud tiny;
  tiny.positions = {{0, 0, 0}};
  tiny.setFields(kLabel);
  ASSERT_TRUE(writeCloudFile(dir + "/one.ply", tiny).ok());
  PointCloud empty;
  ASSERT_TRUE(writeCloudFile(dir + "/empty.ply", empty).ok());
  std::ofstream(dir + "/damaged.model") << "traverse-classify-model 1\nvoxel 0.05\n";
  // 29 points on a slanted line and one whose x is `last` (ASCII PLY).
  const auto line = [&](const std::string& name, const std::string& last) {
    std::ofstream ply(dir + "/" + name);
    ply << "ply\nformat ascii 1.0\nelement vertex 30\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n";
    for (int i = 0; i < 29; ++i) ply << i << ' ' << i % 5 << " 1\n";
    ply << last << " 0 0\n";
  };
  line("nan.ply", "nan");
  line("inf.ply", "inf");
  // The cloud readers skip points with a NaN coordinate (organized clouds): the rest is
  // classified; an infinite one reaches the classifier, which names it.
  const auto nan = traverseCli({"classify", dir + "/nan.ply", "--out", dir + "/nan-out.ply",
                                "--model", f.model});
  EXPECT_EQ(nan.code, 0) << nan.err;
  auto nanOut = readCloudFile(dir + "/nan-out.ply");
  ASSERT_TRUE(nanOut.ok());
  EXPECT_EQ(nanOut->size(), 29u);
  const auto inf = traverseCli({"classify", dir + "/inf.ply", "--out", out, "--model", f.model});
  EXPECT_NE(inf.code, 0);
  EXPECT_EQ(lines(inf.err), 1) << inf.err;
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"classify", dir + "/none.ply", "--out", out, "--model", f.model},
           {"classify", dir + "/one.ply", "--out", out, "--model", f.model},
           {"classify", dir + "/empty.ply", "--out", out, "--model", f.model},
           {"classify", f.test, "--out", out, "--model", dir + "/none.model"},
           {"classify", f.test, "--out", out, "--model", dir + "/damaged.model"},
           {"classify", f.test, "--out", out, "--model", f.train},
           {"classify", f.unlabelled, "--model", f.model, "--evaluate"},
           {"classify", "--train", f.unlabelled, "--save", dir + "/m.model"},
           {"classify", "--train", dir + "/one.ply", "--save", dir + "/m.model"}}) {
    const auto r = traverseCli(args);
    EXPECT_EQ(r.code, 1) << args[1] << ' ' << args.back() << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  EXPECT_FALSE(std::ifstream(out).good());  // nothing written on a failure
  EXPECT_FALSE(std::ifstream(dir + "/m.model").good());
}

}  // namespace
}  // namespace traverse
