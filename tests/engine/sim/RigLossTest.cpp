// --loss on the other rigs: the stop-and-go pan-tilt scanner (seed 001) covered during a
// station scan, and the three-LRF robot (seed 002) covered, spun and skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "TestData.hpp"
#include "io/bag/BagReader.hpp"
#include "sim/Simulator.hpp"

namespace traverse::sim {
namespace {

std::unique_ptr<Session> make(const std::string& scene, const SimulationSettings& settings) {
  auto loaded = loadScene(scene);
  EXPECT_TRUE(loaded.ok());
  auto session = Session::create(*loaded, settings);
  EXPECT_TRUE(session.ok()) << session.error().message;
  return session.ok() ? std::move(session.value()) : nullptr;
}

SimulationSettings panTilt(bool occluded) {
  SimulationSettings s;
  s.pantilt.stepDeg = 5.0;  // 703 points, 14.06 s per station
  s.seed = 6;
  s.writeReference = false;
  if (occluded) s.loss.kinds = {LossKind::Occlusion};
  return s;
}

TEST(PanTiltLossTest, OcclusionCoversPartOfOneStationScan) {
  const auto covered = make("flat-4-rooms", panTilt(true));
  const auto clear = make("flat-4-rooms", panTilt(false));
  ASSERT_NE(covered, nullptr);
  ASSERT_NE(clear, nullptr);
  ASSERT_EQ(covered->losses().size(), 1u);
  const auto& e = covered->losses().front();
  EXPECT_EQ(e.kind, LossKind::Occlusion);
  const auto& stations = covered->stopAndGo().stations;
  ASSERT_EQ(stations.size(), clear->stopAndGo().stations.size());
  std::size_t hit = 0;
  for (std::size_t k = 0; k < stations.size(); ++k) {
    const auto& st = stations[k];
    const auto a = covered->panTilt()->scan(st);
    const auto b = clear->panTilt()->scan(clear->stopAndGo().stations[k]);
    const bool inside = e.time >= st.start && e.time + e.duration <= st.end;
    if (!inside) {  // every other station is the clear session's scan
      EXPECT_EQ(a.cloud.size(), b.cloud.size()) << "station " << k;
      continue;
    }
    ++hit;
    // Points fired while covered: the cover's 0.40-0.50 m returns, about 15 % of them.
    const double rate = covered->settings().pantilt.pointRate;
    const double fired = e.duration * rate;
    std::size_t near = 0;
    for (const auto& p : a.cloud.positions) near += p.norm() <= 0.5001f ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(near), 0.15 * fired, 0.08 * fired) << fired;
    EXPECT_LT(a.cloud.size(), b.cloud.size() - static_cast<std::size_t>(0.7 * fired));
    std::size_t nearClear = 0;
    for (const auto& p : b.cloud.positions) nearClear += p.norm() <= 0.5001f ? 1 : 0;
    EXPECT_EQ(nearClear, 0u);
  }
  EXPECT_EQ(hit, 1u);
  // Spins and jumps are refused for a scanner that stands still, by name.
  auto spin = panTilt(false);
  spin.loss.kinds = {LossKind::Spin};
  auto scene = loadScene("flat-4-rooms");
  auto refused = Session::create(*scene, spin);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("spin"), std::string::npos);
  EXPECT_NE(refused.error().message.find("static-pantilt"), std::string::npos);
}

TEST(HokuyoLossTest, ThreeLrfsAreCoveredSpunAndSkipped) {
  SimulationSettings s;
  s.rig = "hokuyo-3";
  s.duration = 24.0;
  s.seed = 4;
  s.writeReference = false;
  s.loss.kinds = {LossKind::Occlusion, LossKind::Spin, LossKind::Jump};
  const auto session = make("seminar-epochs", s);
  ASSERT_NE(session, nullptr);
  const auto& events = session->losses();
  ASSERT_EQ(events.size(), 3u);
  // Covered: scans wholly inside the window see only the cover (or nothing).
  const auto& occ = events[0];
  std::size_t checked = 0;
  for (const auto& lrf : session->lrfs()) {
    for (std::size_t k = 0; k < lrf->scanCount(); ++k) {
      const auto scan = lrf->scan(k);
      const double t = scan.header.stamp.toSec();
      if (t < occ.time || t + s.hokuyo.scanTime() > occ.time + occ.duration) continue;
      ++checked;
      for (float r : scan.ranges) {
        if (std::isfinite(r)) ASSERT_LE(r, 0.5f) << lrf->mount().topic << " scan " << k;
      }
    }
  }
  EXPECT_GT(checked, 3u * 100u);  // 40 Hz x 3 s on each of the three
  // Spun: the platform's yaw turns at ~3.5 rad/s in the middle of the spin.
  const auto& spin = events[1];
  const double mid = spin.time + spin.duration / 2;
  const auto a = session->groundTruth().at(mid - 0.05), b = session->groundTruth().at(mid + 0.05);
  const double turned = Eigen::AngleAxisd(a->rotation.conjugate() * b->rotation).angle();
  EXPECT_GT(turned / 0.1, 3.0);
  // Skipped: the bag holds no message recorded during the jump.
  const std::string dir = traverse::test::processScratchDir("HokuyoLossTest");
  std::filesystem::remove_all(dir);
  auto report = session->record(dir);
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_GT(report->skippedMessages, 100u);
  auto bag = BagReader::open(dir + "/recording.bag");
  ASSERT_TRUE(bag.ok());
  const auto& jump = events[2];
  std::size_t during = 0, scans = 0;
  ASSERT_TRUE(bag->read({}, [&](const BagMessageView& m) -> Status {
                   const double t = m.time.toSec();
                   during += t >= jump.time && t < jump.time + jump.duration ? 1 : 0;
                   scans += m.connection->type == "sensor_msgs/LaserScan" ? 1 : 0;
                   return {};
                 }).ok());
  EXPECT_EQ(during, 0u);
  EXPECT_GT(scans, 3u * 40u * 15u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace traverse::sim
