// Third-party check: tier4/nebula decoded the 4th VelodyneScan of its VLP-16 dual-return
// bag into nebula_vlp16_dual_groundtruth.pcd. We read the same bag with our rosbag2 reader
// and CDR decoder, decode the packets with Vlp16Decoder and compare point for point.
//
// The PCD is parsed here (a binary PCD with fixed fields) rather than with readCloudFile,
// because PointCloud has no slots for nebula's return_type and channel fields.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <tuple>

#include "RawPcap.hpp"
#include "TestData.hpp"
#include "io/rosbag2/CdrMessages.hpp"
#include "io/rosbag2/Rosbag2Reader.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::sensors {
namespace {

struct GtPoint {
  float x, y, z;
  std::uint8_t intensity, returnType;
  std::uint16_t channel;
  float azimuth, elevation, distance;
  std::uint32_t timeStamp;
};

std::vector<GtPoint> readGroundTruth(const std::string& path) {
  const auto b = test::fileBytes(path);
  const std::string text(b.begin(), b.end());
  const std::string marker = "DATA binary\n";
  const auto at = text.find(marker);
  std::vector<GtPoint> pts;
  if (at == std::string::npos) return pts;
  const std::size_t body = at + marker.size();
  const std::size_t n = (b.size() - body) / 32;
  pts.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &b[body + i * 32];
    GtPoint& g = pts[i];
    std::memcpy(&g.x, p, 4);
    std::memcpy(&g.y, p + 4, 4);
    std::memcpy(&g.z, p + 8, 4);
    g.intensity = p[12];
    g.returnType = p[13];
    std::memcpy(&g.channel, p + 14, 2);
    std::memcpy(&g.azimuth, p + 16, 4);
    std::memcpy(&g.elevation, p + 20, 4);
    std::memcpy(&g.distance, p + 24, 4);
    std::memcpy(&g.timeStamp, p + 28, 4);
  }
  return pts;
}

// nebula's ReturnType codes as they appear in the PCD.
int nebulaCode(ReturnType t) {
  switch (t) {
    case ReturnType::DualIdentical: return 6;
    case ReturnType::DualFirstWeak: return 5;
    case ReturnType::DualLastWeak: return 4;
    case ReturnType::DualFirstStrongest: return 10;
    case ReturnType::DualLastStrongest: return 9;
    default: return -1;
  }
}

TEST(NebulaVlp16, ReproducesNebulasGroundTruthCloud) {
  auto bag = rosbag2::Rosbag2Reader::open(test::realData("velodyne/nebula_vlp16_dual_rosbag2"));
  ASSERT_TRUE(bag.ok()) << bag.error().message;
  auto msgs = bag->readTopic("/velodyne_packets");
  ASSERT_TRUE(msgs.ok()) << msgs.error().message;
  ASSERT_EQ(msgs->size(), 4u);
  // Nebula cuts its clouds at 0° and publishes on the crossing: the cloud published while
  // decoding message 4 holds message 3's tail past 0° (to 2.28°) and message 4 up to 360°.
  // Our sweep assembler does the same when fed the messages in order.
  Vlp16Decoder decoder;
  std::vector<VelodyneSweep> completedInLast;
  std::set<int> lastPairAzimuths;  // raw azimuth [0.01°] of blocks 10/11 of every packet
  for (std::size_t m = 0; m < msgs->size(); ++m) {
    auto scan = rosbag2::decodeVelodyneScan((*msgs)[m].data.data(), (*msgs)[m].data.size());
    ASSERT_TRUE(scan.ok()) << scan.error().message;
    ASSERT_EQ(scan->packets.size(), m == 3 ? 150u : 151u);
    for (const auto& p : scan->packets) {
      lastPairAzimuths.insert(p.data[10 * 100 + 2] | p.data[10 * 100 + 3] << 8);
      auto done = decoder.addPacket(p.data.data(), p.data.size(), p.stamp.toSec());
      ASSERT_TRUE(done.ok()) << done.error().message;
      ASSERT_EQ(decoder.returnMode(), ReturnMode::Dual);
      ASSERT_EQ(decoder.model(), VelodyneModel::Vlp16);
      if (m == 3) {
        for (auto& s : *done) completedInLast.push_back(std::move(s));
      }
    }
  }
  ASSERT_EQ(completedInLast.size(), 1u);
  const VelodyneSweep& sweep = completedInLast.front();
  VelodyneReturns ours;
  ours.xyz = sweep.cloud.positions;
  ours.ring = sweep.cloud.ring;
  ours.intensity = sweep.cloud.intensity;
  ours.returnType = sweep.returnType;
  ours.azimuthDeg = sweep.azimuthDeg;
  ours.distance = sweep.distance;
  const auto gt = readGroundTruth(test::realData("velodyne/nebula_vlp16_dual_groundtruth.pcd"));
  ASSERT_EQ(gt.size(), 14831u);

  // One-to-one matching: same channel (= ring), same raw distance and reflectivity, the
  // nearest unused azimuth within 0.3°.
  std::map<std::tuple<int, int, int>, std::vector<std::size_t>> byKey;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    byKey[{ours.ring[i], static_cast<int>(std::lround(ours.distance[i] / 0.002f)),
           static_cast<int>(ours.intensity[i])}]
        .push_back(i);
  }
  std::vector<bool> used(ours.size(), false);
  std::size_t matched = 0, within1cm = 0, within2cm = 0, within3cm = 0, sameType = 0;
  std::size_t offOnLastPair = 0, off = 0, alignedWithin1cm = 0, notLastPair = 0;
  std::size_t notLastPairWithin1cm = 0;
  for (const auto& g : gt) {
    const auto it = byKey.find({g.channel, static_cast<int>(std::lround(g.distance / 0.002f)),
                                g.intensity});
    if (it == byKey.end()) {
      if (std::getenv("NEBULA_DEBUG")) {
        std::printf("nokey ch %u az %.3f d %.3f i %u rt %u\n", g.channel, g.azimuth * 180 / M_PI,
                    g.distance, g.intensity, g.returnType);
      }
      continue;
    }
    const double gAz = g.azimuth * 180.0 / M_PI;
    double bestAz = 0.5;
    std::size_t bi = ours.size();
    for (std::size_t i : it->second) {
      const double d = std::abs(ours.azimuthDeg[i] - gAz);
      if (!used[i] && std::min(d, 360.0 - d) < bestAz) bestAz = std::min(d, 360.0 - d), bi = i;
    }
    if (bi == ours.size()) {
      if (std::getenv("NEBULA_DEBUG")) {
        std::printf("noaz ch %u az %.3f d %.3f i %u rt %u\n", g.channel, gAz, g.distance,
                    g.intensity, g.returnType);
      }
      continue;
    }
    used[bi] = true;
    ++matched;
    const double e = (ours.xyz[bi] - Eigen::Vector3f(g.x, g.y, g.z)).norm();
    within1cm += e < 0.01;
    within2cm += e < 0.02;
    within3cm += e < 0.03;
    sameType += nebulaCode(ours.returnType[bi]) == g.returnType;
    if (std::getenv("NEBULA_DEBUG") && nebulaCode(ours.returnType[bi]) != g.returnType) {
      std::printf("type ch %u az %.3f d %.3f i %u rt %u ours %d\n", g.channel, gAz, g.distance,
                  g.intensity, g.returnType, nebulaCode(ours.returnType[bi]));
    }
    // Our point turned to nebula's azimuth: isolates range, elevation and intensity.
    const Eigen::Vector3f& q = ours.xyz[bi];
    const float rxy = std::hypot(q.x(), q.y());
    const Eigen::Vector3f turned(rxy * std::cos(g.azimuth), -rxy * std::sin(g.azimuth), q.z());
    alignedWithin1cm += (turned - Eigen::Vector3f(g.x, g.y, g.z)).norm() < 0.01;
    const bool onLastPair =
        lastPairAzimuths.count(static_cast<int>(std::lround(gAz * 100.0)) % 36000) > 0;
    notLastPair += !onLastPair;
    notLastPairWithin1cm += !onLastPair && e < 0.01;
    if (e >= 0.01) {
      ++off;
      offOnLastPair += onLastPair;
    }
    if (std::getenv("NEBULA_DEBUG") && e > 0.01) {
      std::printf("gt ch %u az %.5f d %.3f rt %u | ours az %.5f d %.3f rt %d | %.4f\n", g.channel,
                  gAz, g.distance, g.returnType, ours.azimuthDeg[bi], ours.distance[bi],
                  nebulaCode(ours.returnType[bi]), e);
    }
  }
  if (std::getenv("NEBULA_DEBUG")) {
    for (std::size_t i = 0; i < ours.size(); ++i) {
      if (!used[i]) {
        std::printf("unmatched ours ring %u az %.3f d %.3f i %.0f\n", ours.ring[i],
                    ours.azimuthDeg[i], ours.distance[i], ours.intensity[i]);
      }
    }
  }
  std::printf("aligned to nebula's azimuth within 1 cm %zu; off the last block pairs %zu, of "
              "which within 1 cm %zu\n", alignedWithin1cm, notLastPair, notLastPairWithin1cm);
  std::printf("nebula GT %zu points, ours %zu; matched %zu; within 1/2/3 cm %zu/%zu/%zu; "
              "same return type %zu; off by >= 1 cm %zu, of which at a packet's last block "
              "pair azimuth %zu\n",
              gt.size(), ours.size(), matched, within1cm, within2cm, within3cm, sameType, off,
              offOnLastPair);
  // Counts agree within 0.5 %: nebula hands the packet that straddles 0° to the next cloud,
  // we split at the firing, so our sweep keeps ~50 returns within 1° of the cut that nebula
  // leaves out.
  EXPECT_NEAR(static_cast<double>(ours.size()), static_cast<double>(gt.size()), 0.005 * gt.size());
  std::size_t unmatchedAwayFromCut = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const double a = ours.azimuthDeg[i];
    unmatchedAwayFromCut += !used[i] && std::min(a, 360.0 - a) > 1.0;
  }
  EXPECT_LE(unmatchedAwayFromCut, 2u) << "one dual pair at 325.9° nebula reports once";
  EXPECT_GE(matched, static_cast<std::size_t>(0.995 * gt.size()));
  EXPECT_GE(sameType, static_cast<std::size_t>(0.999 * matched));
  // Range, elevation and frame agree to 1 cm for every matched point once turned to nebula's
  // azimuth; as decoded, 99 % of the points off the last block pairs agree to 1 cm and 97 %
  // of all points agree to 2 cm. Measured: 14454 of 14831 within 2 cm (97.46 %), the bound
  // is 14386, 68 points below. That margin is right as it is: the figure comes from fixed
  // packets through a deterministic decoder, so only the last bits of float trigonometry
  // can move between CPUs (libm's FMA and non-FMA paths), and they can only move a point
  // whose error lies within a few micrometres of 2 cm; 2 points lie within 0.1 mm of it and
  // 27 within 1 mm.
  EXPECT_GE(alignedWithin1cm, static_cast<std::size_t>(0.995 * matched));
  EXPECT_GE(notLastPairWithin1cm, static_cast<std::size_t>(0.99 * notLastPair));
  EXPECT_GE(within2cm, static_cast<std::size_t>(0.97 * gt.size()));
  EXPECT_GE(offOnLastPair, static_cast<std::size_t>(0.9 * off));
}

}  // namespace
}  // namespace traverse::sensors
