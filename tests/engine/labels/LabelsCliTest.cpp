// `traverse labels`, run in-process as a user calls it: the labelled cloud written to PLY and
// read back (the same labels as the engine gives), the per-label counts and the IoU table
// with --truth, and the exit codes of wrong flags and bad files.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>

#include "CliRun.hpp"
#include "EpochSessions.hpp"
#include "SceneReference.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"
#include "labels/PointLabels.hpp"

namespace traverse {
namespace {

using test::traverseCli;

struct Files {
  std::string cloud;      // lab-13m's reference without its labels
  std::string reference;  // the same with its labels (the truth)
  PointCloud points;
};

// The lab-13m reference cloud (seed 3) as two PLY files, once per process.
const Files& labFiles() {
  static const Files files = [] {
    Files f;
    const std::string dir = test::processScratchDir("labels_cli");
    PointCloud ref = test::sceneReference("lab-13m", 3).cloud;
    f.reference = dir + "/reference.ply";
    EXPECT_TRUE(writeCloudFile(f.reference, ref).ok());
    f.points = ref;
    f.points.setFields(ref.fields() & ~std::uint32_t(kLabel));
    f.cloud = dir + "/cloud.ply";
    EXPECT_TRUE(writeCloudFile(f.cloud, f.points).ok());
    return f;
  }();
  return files;
}

// The printed IoU of `name` ("  wall     0.973  (TP ..."), or -1.
double printedIou(const std::string& out, const std::string& name) {
  const std::string key = "\n  " + name + " ";
  const auto at = out.find(key);
  if (at == std::string::npos) return -1;
  return std::stod(out.substr(at + key.size()));
}

TEST(LabelsCli, WritesTheLabelsToPlyAndReadsThemBack) {
  const Files& f = labFiles();
  const std::string out = test::scratchDir() + "/labelled.ply";
  const auto r = traverseCli({"labels", f.cloud, out, "--truth", f.reference});
  ASSERT_EQ(r.code, 0) << r.err;
  std::cout << r.out;
  EXPECT_NE(r.out.find("labels: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("floor"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean IoU"), std::string::npos) << r.out;
  auto back = readCloudFile(out);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back->has(kLabel));
  ASSERT_EQ(back->size(), f.points.size());
  auto engine = labels::labelPoints(f.points.positions);
  ASSERT_TRUE(engine.ok());
  EXPECT_EQ(back->label, engine->label);
  // The reference is in IN's frame: every point has its truth (IoU printed per label).
  for (const char* name : {"floor", "ceiling", "wall", "pillar", "clutter"}) {
    EXPECT_NE(r.out.find(std::string("  ") + name), std::string::npos) << name << "\n" << r.out;
  }
  EXPECT_NE(r.out.find(" 0 unknown"), std::string::npos) << r.out;
  // The noise-free reference: measured floor 0.982, ceiling 0.987, wall 0.954 (bounds 0.03
  // below).
  EXPECT_GT(printedIou(r.out, "floor"), 0.95);
  EXPECT_GT(printedIou(r.out, "ceiling"), 0.95);
  EXPECT_GT(printedIou(r.out, "wall"), 0.92);
}

// A SLAM result folder as IN, scored against its session's reference after --register (the
// SLAM's frame is its own): the figures of LabelsSurveyTest.TunedScene (measured floor 0.932,
// ceiling 0.970, wall 0.973; bounds 0.03 below).
TEST(LabelsCli, RegistersASlamResultOntoItsReference) {
  sim::SimulationSettings s;
  s.seed = 1;
  s.rig = "backpack-vlp16";
  s.duration = 20.0;
  s.cameras.enabled = false;
  const test::EpochSession run = test::slamSession("lab-13m", s);
  const std::string out = test::scratchDir() + "/labelled.ply";
  const auto r = traverseCli(
      {"labels", run.slam, out, "--truth", run.session + "/gt_cloud.ply", "--register"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::cout << r.out;
  EXPECT_NE(r.out.find("registered onto the reference"), std::string::npos) << r.out;
  EXPECT_GT(printedIou(r.out, "floor"), 0.90);
  EXPECT_GT(printedIou(r.out, "ceiling"), 0.94);
  EXPECT_GT(printedIou(r.out, "wall"), 0.94);
  // Without --register the frames differ: the same labels score far lower.
  const auto raw = traverseCli({"labels", run.slam, out, "--truth", run.session + "/gt_cloud.ply"});
  ASSERT_EQ(raw.code, 0) << raw.err;
  EXPECT_LT(printedIou(raw.out, "wall"), 0.5) << raw.out;
}

// LAS carries the label as the point's classification (and reads it back as the label).
TEST(LabelsCli, WritesTheLabelsToLas) {
  const Files& f = labFiles();
  const std::string out = test::scratchDir() + "/labelled.las";
  const auto r = traverseCli({"labels", f.cloud, out});
  ASSERT_EQ(r.code, 0) << r.err;
  auto back = readCloudFile(out);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back->has(kLabel));
  auto engine = labels::labelPoints(f.points.positions);
  ASSERT_TRUE(engine.ok());
  EXPECT_EQ(back->label, engine->label);
}

TEST(LabelsCli, HelpAndUsageErrors) {
  const auto help = traverseCli({"labels", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("Usage: traverse labels"), std::string::npos) << help.out;
  const Files& f = labFiles();
  const std::string out = test::scratchDir() + "/x.ply";
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"labels"},
                                             {"labels", f.cloud},
                                             {"labels", f.cloud, out, "--attach-distance", "-1"},
                                             {"labels", f.cloud, out, "--attach-distance", "0"},
                                             {"labels", f.cloud, out, "--threads", "0"},
                                             {"labels", f.cloud, out, "--min-clear-height", "abc"},
                                             {"labels", f.cloud, out, "--no-such-flag"}}) {
    const auto r = traverseCli(args);
    EXPECT_EQ(r.code, 2) << args.back() << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(LabelsCli, BadFilesFail) {
  const std::string dir = test::scratchDir();
  const auto missing = traverseCli({"labels", dir + "/none.ply", dir + "/out.ply"});
  EXPECT_EQ(missing.code, 1) << missing.err;
  // A cloud with too few points, and a truth without labels.
  PointCloud tiny;
  tiny.positions = {{0, 0, 0}, {1, 0, 0}};
  ASSERT_TRUE(writeCloudFile(dir + "/tiny.ply", tiny).ok());
  const auto few = traverseCli({"labels", dir + "/tiny.ply", dir + "/out.ply"});
  EXPECT_NE(few.code, 0);
  EXPECT_EQ(std::count(few.err.begin(), few.err.end(), '\n'), 1) << few.err;
  const Files& f = labFiles();
  const auto truth = traverseCli({"labels", f.cloud, dir + "/out.ply", "--truth", f.cloud});
  EXPECT_EQ(truth.code, 1) << truth.err;
  EXPECT_NE(truth.err.find("no label field"), std::string::npos) << truth.err;
  EXPECT_FALSE(std::ifstream(dir + "/out.ply").good());  // nothing written on a failure
}

}  // namespace
}  // namespace traverse
