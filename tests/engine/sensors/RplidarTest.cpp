// Slamtec RPLidar A1 protocol (sensors/Rplidar.hpp) on the simulated rover's horizontal
// RPLidar: its LaserScans sent as the device would (GET_HEALTH and GET_INFO replies, then a
// SCAN descriptor and 5-byte nodes), parsed back within the protocol's quantisation.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "SimSessions.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sensors/Rplidar.hpp"

namespace traverse::sensors {
namespace {

std::vector<msg::LaserScan> roverScans() {
  sim::SimulationSettings s;
  s.rig = "rover-2d";
  s.duration = 4.0;
  s.writeReference = false;
  const std::string session = test::simulatedSession("lab-13m", s);
  std::vector<msg::LaserScan> out;
  auto bag = BagReader::open(session + "/recording.bag");
  EXPECT_TRUE(bag.ok());
  if (!bag.ok()) return out;
  BagQuery q;
  q.topics = {"/scan_horizontal"};
  EXPECT_TRUE(bag->read(q, [&](const BagMessageView& m) -> Status {
                  auto scan = ros::decode<msg::LaserScan>(m.data, m.size);
                  if (!scan) return scan.error();
                  out.push_back(std::move(*scan));
                  return {};
                }).ok());
  return out;
}

// The nodes of a LaserScan as an RPLidar reports them: clockwise degrees, mm, 0 = no return.
std::vector<RplidarNode> nodesOf(const msg::LaserScan& scan) {
  std::vector<RplidarNode> out;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double ccw = (scan.angleMin + i * scan.angleIncrement) * 180.0 / M_PI;
    RplidarNode n;
    n.start = i == 0;
    n.angleDeg = std::fmod(720.0 - ccw, 360.0);
    const float r = scan.ranges[i];
    const bool hit = std::isfinite(r) && r >= scan.rangeMin && r <= scan.rangeMax;
    n.distanceMm = hit ? r * 1000.0 : 0.0;
    n.quality = hit ? 47 : 0;
    out.push_back(n);
  }
  return out;
}

std::vector<std::uint8_t> deviceStream(const std::vector<msg::LaserScan>& scans) {
  std::vector<std::uint8_t> out;
  auto add = [&](const std::vector<std::uint8_t>& b) { out.insert(out.end(), b.begin(), b.end()); };
  add(rplidarDescriptor(3, false, RplidarType::Health));
  add({2, 0x34, 0x12});  // health: error 0x1234 (the motor must be reset)
  add(rplidarDescriptor(20, false, RplidarType::Info));
  add({0x18, 29, 1, 7, 0xDE, 0xAD, 0xBE, 0xEF, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  add(rplidarDescriptor(5, true, RplidarType::ScanNode));
  for (const auto& s : scans) {
    for (const auto& n : nodesOf(s)) {
      std::uint8_t b[5];
      encodeRplidarNode(n, b);
      out.insert(out.end(), b, b + 5);
    }
  }
  return out;
}

void expectSame(const std::vector<RplidarNode>& got, const std::vector<RplidarNode>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].start, want[i].start);
    double da = std::abs(got[i].angleDeg - want[i].angleDeg);
    da = std::min(da, 360.0 - da);
    EXPECT_LE(da, 1.0 / 128 + 1e-9) << i;            // angle_q6: 1/64 degree
    EXPECT_NEAR(got[i].distanceMm, want[i].distanceMm, 0.125 + 1e-4) << i;  // distance_q2
    EXPECT_EQ(got[i].quality, want[i].quality);
  }
}

TEST(Rplidar, SimulatedRoverScansRoundTripThroughTheProtocol) {
  const auto scans = roverScans();
  ASSERT_GT(scans.size(), 20u);
  const auto bytes = deviceStream(scans);
  RplidarParser parser;
  RplidarParser::Output all;
  for (std::size_t i = 0; i < bytes.size(); i += 37) {  // serial reads of odd sizes
    auto o = parser.feed(bytes.data() + i, std::min<std::size_t>(37, bytes.size() - i));
    all.responses.insert(all.responses.end(), o.responses.begin(), o.responses.end());
    all.scans.insert(all.scans.end(), o.scans.begin(), o.scans.end());
  }
  EXPECT_EQ(parser.badNodes(), 0u);
  EXPECT_EQ(parser.skippedBytes(), 0u);
  ASSERT_EQ(all.responses.size(), 2u);
  auto health = decodeRplidarHealth(all.responses[0]);
  ASSERT_TRUE(health.ok());
  EXPECT_EQ(health->status, 2);
  EXPECT_EQ(health->errorCode, 0x1234);
  auto info = decodeRplidarInfo(all.responses[1]);
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->model, 0x18);
  EXPECT_EQ(info->firmwareMajor, 1);
  EXPECT_EQ(info->firmwareMinor, 29);
  EXPECT_EQ(info->serial, "DEADBEEF0102030405060708090A0B0C");
  // Every scan but the last (which ends only when the next one starts).
  ASSERT_EQ(all.scans.size(), scans.size() - 1);
  std::size_t nodes = 0;
  for (std::size_t k = 0; k + 1 < scans.size(); ++k) {
    expectSame(all.scans[k], nodesOf(scans[k]));
    nodes += all.scans[k].size();
  }
  std::cout << all.scans.size() << " scans, " << nodes << " nodes within 1/128 deg and 0.125 mm\n";
}

// A damaged node (a check bit lost on the line) is counted, the parser slides until nodes
// line up again, and the scans after the damaged one come through exactly.
TEST(Rplidar, ADamagedNodeIsCountedAndTheStreamRecovers) {
  const auto scans = roverScans();
  ASSERT_GT(scans.size(), 10u);
  auto bytes = deviceStream(scans);
  const std::size_t header = 7 + 3 + 7 + 20 + 7;
  std::size_t at = header;
  for (std::size_t k = 0; k < 3; ++k) at += 5 * scans[k].ranges.size();
  bytes[at + 5 * 100 + 1] &= 0xFE;  // scan 3, node 100: C = 0
  bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at + 5 * 200));  // and a byte lost
  RplidarParser parser;
  auto out = parser.feed(bytes.data(), bytes.size());
  EXPECT_GE(parser.badNodes(), 1u);
  ASSERT_GE(out.scans.size(), scans.size() - 3);
  // From scan 5 on (two scans after the damage) everything is exact again.
  const std::size_t shift = out.scans.size() - (scans.size() - 1);
  for (std::size_t k = 5; k + 1 < scans.size(); ++k) {
    expectSame(out.scans[k + shift], nodesOf(scans[k]));
  }
  std::cout << parser.badNodes() << " damaged node windows counted; scans 5.." << scans.size() - 2
            << " exact\n";
}

TEST(Rplidar, RequestsCarryTheirChecksum) {
  EXPECT_EQ(rplidarRequest(RplidarCommand::Scan), (std::vector<std::uint8_t>{0xA5, 0x20}));
  const auto express = rplidarRequest(RplidarCommand::ExpressScan, {0, 0, 0, 0, 0});
  ASSERT_EQ(express.size(), 9u);
  EXPECT_EQ(express[2], 5);
  std::uint8_t sum = 0;
  for (std::size_t i = 0; i + 1 < express.size(); ++i) sum ^= express[i];
  EXPECT_EQ(express.back(), sum);
  EXPECT_EQ(express.back(), 0xA5 ^ 0x82 ^ 5);
}

}  // namespace
}  // namespace traverse::sensors
