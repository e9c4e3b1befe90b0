// The least-blurred frame per keyframe and camera: on a simulated backpack-vlp16 recording
// against the simulator's known blur (images.json), on a hand-made bag with corrupt and raw
// frames, and end to end through runSlam (posetree.json images with their files).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <unistd.h>

#include "SimSessions.hpp"
#include "TestData.hpp"
#include "core/Trajectory.hpp"
#include "images/ImageSelection.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sim/Simulator.hpp"
#include "slam/Slam.hpp"

namespace traverse::images {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Simulated sessions shared by the tests of this file, made once per simulator build.
std::string session(const std::string& scene, double seconds, std::uint64_t seed) {
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.duration = seconds;
  s.seed = seed;
  s.writeReference = false;
  return test::simulatedSession(scene, s);
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// Keyframes as the SLAM makes them (a node after 1 m or 15 deg), on the true poses at the
// sweep stamps; each span runs from its first sweep to the end of its last one.
std::vector<KeyframeSpan> truthKeyframes(const BagReader& bag, const Trajectory& truth) {
  std::vector<double> stamps;
  BagQuery q;
  q.topics = {"/velodyne_points"};
  auto st = bag.read(q, [&](const BagMessageView& m) -> Status {
    auto h = ros::decodeHeader(m.data, m.size);
    if (h) stamps.push_back(h->stamp.toSec());
    return Status::success();
  });
  EXPECT_TRUE(st.ok());
  std::vector<KeyframeSpan> spans;
  std::optional<StampedPose> last;
  for (std::size_t k = 0; k < stamps.size(); ++k) {
    auto p = truth.at(stamps[k]);
    if (!p) continue;
    const double end = stamps[k] + 0.1;
    if (last && (p->translation - last->translation).norm() < 1.0 &&
        p->rotation.angularDistance(last->rotation) < 15.0 * M_PI / 180.0) {
      spans.back().to = end;
      continue;
    }
    last = *p;
    spans.push_back({static_cast<std::uint32_t>(spans.size()), stamps[k], end});
  }
  return spans;
}

struct TruthFrame {
  double stamp, blur, sharpness;
};

// Below half a pixel the simulator applies no motion kernel: such frames are equally sharp.
double effectiveBlur(double blurLength) { return blurLength < 0.5 ? 0.0 : blurLength; }

// The whole blur of a simulated frame as a standard deviation [px]: the optics' 0.5 px
// Gaussian and the motion kernel, a box of blurLength px (variance L^2 / 12). Frames whose
// whole blur differs by under 1 % (e.g. motion kernels of 1.394 and 1.396 px: 0.03 %) are
// the same image up to JPEG noise: either is the least-blurred one.
double wholeBlur(double blurLength) {
  const double motion = effectiveBlur(blurLength);
  return std::sqrt(0.25 + motion * motion / 12.0);
}
constexpr double kIndistinguishable = 0.01;

struct ChoiceCount {
  std::size_t pairs = 0, right = 0, tied = 0, close = 0, candidates = 0;
  double lostBlur = 0.0;
};

// The choices on one simulated session against its known blur (images.json).
void countChoices(const std::string& dir, const std::string& out, ChoiceCount& n) {
  auto bag = BagReader::open(dir + "/recording.bag");
  ASSERT_TRUE(bag.ok()) << bag.error().message;
  auto truth = readTum(dir + "/trajectory_gt.tum");
  ASSERT_TRUE(truth.ok());
  const auto spans = truthKeyframes(*bag, *truth);
  ASSERT_GE(spans.size(), 40u);
  std::map<std::string, std::vector<TruthFrame>> frames;
  const json images = readJson(dir + "/images.json");
  for (const auto& f : images["frames"]) {
    frames[f["topic"].get<std::string>()].push_back({f["stamp"], f["blurLength"], f["sharpness"]});
  }
  ASSERT_EQ(frames.size(), 2u);
  auto chosen = chooseImages(*bag, spans, out);
  ASSERT_TRUE(chosen.ok()) << chosen.error().message;
  ASSERT_EQ(chosen->size(), spans.size());
  for (std::size_t k = 0; k < spans.size(); ++k) {
    ASSERT_EQ((*chosen)[k].size(), 2u) << "keyframe " << k << " lacks a camera";
    for (const auto& c : (*chosen)[k]) {
      EXPECT_TRUE(c.camera == "front" || c.camera == "back") << c.camera;
      EXPECT_TRUE(fs::exists(out + "/" + c.file)) << c.file;
      // The candidates are the frames in the span (else within 0.5 s of it), nothing else.
      std::vector<TruthFrame> near;
      for (double w : {0.0, 0.5}) {
        for (const auto& f : frames[c.topic]) {
          if (f.stamp >= spans[k].from - w - 1e-6 && f.stamp <= spans[k].to + w + 1e-6) {
            near.push_back(f);
          }
        }
        if (!near.empty()) break;
      }
      ASSERT_EQ(c.candidates.size(), near.size()) << c.topic << " keyframe " << k;
      const auto best = std::min_element(near.begin(), near.end(), [](auto& a, auto& b) {
        return effectiveBlur(a.blur) < effectiveBlur(b.blur);
      });
      const auto picked = std::find_if(near.begin(), near.end(), [&](const TruthFrame& f) {
        return std::abs(f.stamp - c.stamp) < 1e-4;
      });
      ASSERT_NE(picked, near.end()) << "the chosen stamp is not a frame of " << c.topic;
      const double loss = effectiveBlur(picked->blur) - effectiveBlur(best->blur);
      ++n.pairs;
      n.candidates += near.size();
      n.right += loss < 1e-9;
      n.tied += wholeBlur(picked->blur) <= (1 + kIndistinguishable) * wholeBlur(best->blur);
      n.close += loss <= 0.1 * effectiveBlur(best->blur) + 1e-9;
      n.lostBlur = std::max(n.lostBlur, loss);
      if (loss >= 1e-9) {
        std::cout << "miss: " << fs::path(dir).filename().string() << " keyframe " << k << " "
                  << c.camera << " picked blur " << picked->blur << " px (score " << c.score
                  << "), best " << best->blur << " px\n";
      }
    }
  }
}

// Four simulated backpack sessions (those of bench_images): corridor-55m seeds 2 and 3 and
// corridor-room seed 4 for 40 s, hall-glass seed 7 with its walking people for 60 s, ~560
// (pose, camera) pairs. The images, and so these counts, are the same on every x86-64 CPU
// (sim/RayCaster.cpp; the "isa" ctest entries re-run this test with Embree's SSE2 and AVX2
// kernels). Measured: 531 of 556 strictly least-blurred (95.5 %), 533 counting frames of
// indistinguishable blur (95.9 %), 546 within 10 % of the least blur (98.2 %). The focus
// score resolves blurs about 5 % apart; nearer ones are a coin toss (docs/images.md). Each
// bound sits 1.5 to 2.5 points (8 to 14 pairs) below the figure, so a change that loses a
// handful of near-ties still passes and one that loses real choices does not.
TEST(ImageSelection, ChoosesTheKnownLeastBlurredFrameOnFourSimulatedSessions) {
  struct Walk {
    const char* scene;
    double seconds;
    std::uint64_t seed;
  };
  ChoiceCount n;
  const std::string out = test::scratchDir();
  for (const Walk& w : {Walk{"corridor-55m", 40.0, 2}, Walk{"corridor-55m", 40.0, 3},
                        Walk{"hall-glass", 60.0, 7}, Walk{"corridor-room", 40.0, 4}}) {
    const std::string images = out + "/" + w.scene + "." + std::to_string(w.seed);
    countChoices(session(w.scene, w.seconds, w.seed), images, n);
  }
  const auto share = [&](std::size_t k) {
    return static_cast<double>(k) / static_cast<double>(n.pairs);
  };
  std::cout << "least-blurred frame chosen for " << n.right << " of " << n.pairs
            << " (pose, camera) pairs = " << 100.0 * share(n.right) << " %; " << n.tied
            << " counting frames of indistinguishable blur (whole blur within 1 %) = "
            << 100.0 * share(n.tied) << " %; within 10 % of the least blur: "
            << 100.0 * share(n.close) << " %; "
            << static_cast<double>(n.candidates) / static_cast<double>(n.pairs)
            << " candidates per pair, worst extra blur " << n.lostBlur << " px\n";
  ASSERT_GE(n.pairs, 500u);
  EXPECT_GE(share(n.right), 0.93);   // measured 95.5 %
  EXPECT_GE(share(n.tied), 0.94);    // measured 95.9 %
  EXPECT_GE(share(n.close), 0.965);  // measured 98.2 %
}

// A two-camera bag made by hand: a JPEG topic with a corrupt frame and a raw topic with a
// short frame. The corrupt frames are skipped with warnings; the sharpest good frame wins.
TEST(ImageSelection, SkipsCorruptFramesWithAWarningAndWritesRawFramesAsJpeg) {
  const std::string out = test::scratchDir();
  const cv::Mat photo = cv::imread(test::realData("images/stereo_mrpt/2_left.jpg"));
  ASSERT_FALSE(photo.empty());
  cv::Mat soft, softer;
  cv::GaussianBlur(photo, soft, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(photo, softer, cv::Size(0, 0), 3.0);
  auto writer = BagWriter::open(out + "/cams.bag");
  ASSERT_TRUE(writer.ok());
  const auto& ci = ros::typeInfo<msg::CompressedImage>();
  const auto& ri = ros::typeInfo<msg::Image>();
  const auto jpegTopic = writer->addConnection("/cams/front/image_raw/compressed", ci.type,
                                               ci.md5sum, ci.definition);
  const auto rawTopic = writer->addConnection("/cams/back/image_raw", ri.type, ri.md5sum,
                                              ri.definition);
  const double t0 = 100.0;
  std::vector<std::vector<std::uint8_t>> frontBytes;
  auto jpeg = [&](double t, std::vector<std::uint8_t> bytes) {
    msg::CompressedImage m;
    m.header.stamp = msg::Time::fromSec(t);
    m.format = "jpeg";
    m.data = std::move(bytes);
    frontBytes.push_back(m.data);
    ASSERT_TRUE(writer->write(jpegTopic, m.header.stamp, ros::encode(m)).ok());
  };
  auto raw = [&](double t, const cv::Mat& bgr, std::size_t rows) {
    msg::Image m;
    m.header.stamp = msg::Time::fromSec(t);
    m.width = static_cast<std::uint32_t>(bgr.cols);
    m.height = static_cast<std::uint32_t>(bgr.rows);
    m.encoding = "bgr8";
    m.step = static_cast<std::uint32_t>(bgr.cols * 3);
    for (std::size_t r = 0; r < rows; ++r) {
      const auto* p = bgr.ptr<std::uint8_t>(static_cast<int>(r));
      m.data.insert(m.data.end(), p, p + m.step);
    }
    ASSERT_TRUE(writer->write(rawTopic, m.header.stamp, ros::encode(m)).ok());
  };
  std::vector<std::uint8_t> encoded;
  cv::imencode(".jpg", soft, encoded);
  jpeg(t0 + 0.0, encoded);
  std::vector<std::uint8_t> corrupt = encoded;
  for (std::size_t i = 2; i < 400; ++i) corrupt[i] = 0x55;
  jpeg(t0 + 0.1, corrupt);  // would be the middle frame
  cv::imencode(".jpg", photo, encoded);
  jpeg(t0 + 0.2, encoded);  // the sharp one
  cv::imencode(".jpg", softer, encoded);
  jpeg(t0 + 0.3, encoded);
  raw(t0 + 0.0, softer, static_cast<std::size_t>(photo.rows));
  raw(t0 + 0.1, photo, static_cast<std::size_t>(photo.rows));
  raw(t0 + 0.2, photo, 10);  // short: the data ends after 10 rows
  raw(t0 + 0.3, soft, static_cast<std::size_t>(photo.rows));
  ASSERT_TRUE(writer->close().ok());

  auto bag = BagReader::open(out + "/cams.bag");
  ASSERT_TRUE(bag.ok());
  const auto cams = cameraTopics(*bag);
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].camera, "back");
  EXPECT_EQ(cams[1].camera, "front");
  std::vector<std::string> warnings;
  Progress progress({}, [&](const std::string& w) { warnings.push_back(w); });
  const std::vector<KeyframeSpan> spans = {
      {7, t0 - 0.05, t0 + 0.35},   // all frames
      {8, t0 + 0.6, t0 + 0.7},     // none inside: the frames within 0.5 s (0.1 .. 0.3)
      {9, t0 + 5.0, t0 + 6.0}};    // none near
  auto chosen = chooseImages(*bag, spans, out, {}, progress);
  ASSERT_TRUE(chosen.ok()) << chosen.error().message;
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("/cams/front/image_raw/compressed frame at 100.100 s"),
            std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("/cams/back/image_raw frame at 100.200 s"), std::string::npos)
      << warnings[1];
  ASSERT_EQ((*chosen)[0].size(), 2u);
  const auto& back = (*chosen)[0][0];
  const auto& front = (*chosen)[0][1];
  EXPECT_EQ(front.camera, "front");
  EXPECT_NEAR(front.stamp, t0 + 0.2, 1e-6);
  EXPECT_EQ(front.candidates.size(), 3u);  // the corrupt frame is not a candidate
  EXPECT_EQ(front.file, "images/kf0007_front.jpg");
  std::ifstream written(out + "/" + front.file, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(written),
                                        std::istreambuf_iterator<char>()};
  EXPECT_TRUE(bytes == frontBytes[2]) << "the chosen JPEG is written as it is in the bag";
  EXPECT_EQ(back.camera, "back");
  EXPECT_NEAR(back.stamp, t0 + 0.1, 1e-6);
  EXPECT_EQ(back.candidates.size(), 3u);
  const cv::Mat backImage = cv::imread(out + "/" + back.file);
  EXPECT_EQ(backImage.cols, photo.cols);
  EXPECT_EQ(backImage.rows, photo.rows);
  for (const auto& c : front.candidates) EXPECT_LE(c.score, front.score);

  ASSERT_EQ((*chosen)[1].size(), 2u);
  EXPECT_NEAR((*chosen)[1][1].stamp, t0 + 0.2, 1e-6);
  EXPECT_EQ((*chosen)[1][1].candidates.size(), 2u);  // 0.2 and 0.3 (0.1 is corrupt)
  EXPECT_TRUE((*chosen)[2].empty());

  // Bad spans and settings are refused in one sentence.
  EXPECT_FALSE(chooseImages(*bag, {{0, 2.0, 1.0}}, out).ok());
  SelectionSettings bad;
  bad.nearWindow = -1;
  EXPECT_FALSE(chooseImages(*bag, spans, out, bad).ok());
}

TEST(ImageSelection, RunSlamWritesAFrontAndBackImagePerPoseTreeNode) {
  const std::string dir = session("lab-13m", 6.0, 5);
  const std::string out = test::scratchDir();
  slam::SlamConfig config;
  config.processName = "lab images";
  config.bagPath = dir + "/recording.bag";
  auto result = slam::runSlam(config, out);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const json tree = readJson(out + "/posetree.json");
  ASSERT_GE(tree["keyframes"].size(), 3u);
  ASSERT_EQ(result->keyframes.size(), tree["keyframes"].size());
  for (const auto& node : tree["keyframes"]) {
    for (const char* cam : {"front", "back"}) {
      ASSERT_TRUE(node["images"].contains(cam)) << "node " << node["id"] << " lacks " << cam;
      const auto& im = node["images"][cam];
      EXPECT_EQ(im["topic"], std::string("/camera/") + cam + "/image_raw/compressed");
      EXPECT_TRUE(fs::exists(out + "/" + im["file"].get<std::string>())) << im["file"];
      EXPECT_FALSE(im["candidates"].empty());
      // The chosen frame is one of the candidates, with its whole-frame score.
      int same = 0;
      for (const auto& c : im["candidates"]) {
        same += std::abs(c["stamp"].get<double>() - im["stamp"].get<double>()) < 1e-6 &&
                c["score"].get<double>() == im["score"].get<double>();
      }
      EXPECT_EQ(same, 1) << "node " << node["id"] << " " << cam;
      EXPECT_GT(im["score"].get<double>(), 0.0);
    }
  }
  for (const auto& k : result->keyframes) EXPECT_EQ(k.images.size(), 2u);
}

}  // namespace
}  // namespace traverse::images
