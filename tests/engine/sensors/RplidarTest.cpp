// Slamtec RPLidar A1 protocol (sensors/Rplidar.hpp) on the simulated rover's horizontal
// RPLidar: its LaserScans sent as the device would (GET_HEALTH and GET_INFO replies, then a
// SCAN descriptor and 5-byte nodes), parsed back within the protocol's quantisation; and
// the same scans as EXPRESS_SCAN capsules, plus a capsule computed by hand from the
// protocol document's field layout and angle formula.
#include <gtest/gtest.h>

#include <algorithm>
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


// The simulated scans as the A1 turns (clockwise from 0 degrees): scan by scan, the
// samples in increasing clockwise angle.
std::vector<RplidarNode> clockwiseSamples(const std::vector<msg::LaserScan>& scans) {
  std::vector<RplidarNode> out;
  for (const auto& s : scans) {
    auto nodes = nodesOf(s);
    std::stable_sort(nodes.begin(), nodes.end(),
                     [](const RplidarNode& a, const RplidarNode& b) { return a.angleDeg < b.angleDeg; });
    for (auto& n : nodes) {
      n.quality = 0;                               // express samples carry none
      n.distanceMm = std::round(n.distanceMm * 4) / 4;  // as far as the sim goes (0.5 mm)
    }
    out.insert(out.end(), nodes.begin(), nodes.end());
  }
  return out;
}

TEST(Rplidar, SimulatedScansRoundTripThroughExpressCapsules) {
  const auto scans = roverScans();
  ASSERT_GT(scans.size(), 20u);
  auto samples = clockwiseSamples(scans);
  // A real motor's samples are not on whole degrees: move each by 0.1 .. 0.46 degree (order
  // and wraps kept, none within the 1/16 degree of dθ's rounding of 0), so the compensation
  // dθ carries the difference.
  for (std::size_t i = 0; i < samples.size(); ++i) {
    samples[i].angleDeg += 0.1 + 0.04 * static_cast<double>((i * 7919) % 10);
  }
  std::vector<std::uint8_t> bytes = rplidarDescriptor(kRplidarCapsuleSize, true, RplidarType::ExpressCapsule);
  const std::size_t capsules = samples.size() / 32 - 1;  // each needs the next one's start
  for (std::size_t c = 0; c < capsules; ++c) {
    const auto capsule = rplidarCapsuleFor(&samples[32 * c], samples[32 * (c + 1)].angleDeg, c == 0);
    std::uint8_t b[kRplidarCapsuleSize];
    encodeRplidarCapsule(capsule, b);
    bytes.insert(bytes.end(), b, b + kRplidarCapsuleSize);
  }
  RplidarParser parser;
  std::vector<RplidarNode> got;
  std::size_t scanCount = 0;
  for (std::size_t i = 0; i < bytes.size(); i += 61) {
    auto o = parser.feed(bytes.data() + i, std::min<std::size_t>(61, bytes.size() - i));
    for (const auto& s : o.scans) {
      got.insert(got.end(), s.begin(), s.end());
      ++scanCount;
    }
  }
  EXPECT_EQ(parser.badCapsules(), 0u);
  EXPECT_EQ(parser.skippedBytes(), 0u);
  EXPECT_EQ(parser.capsules(), capsules);
  // Whole scans: all but the last started (cut at the wrap to 0 degrees) and the one in
  // progress; the samples come back in order.
  ASSERT_GE(scanCount, scans.size() - 2);
  double worstAngle = 0, worstDistance = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    double da = std::abs(got[i].angleDeg - samples[i].angleDeg);
    worstAngle = std::max(worstAngle, std::min(da, 360.0 - da));
    worstDistance = std::max(worstDistance, std::abs(got[i].distanceMm - samples[i].distanceMm));
    EXPECT_EQ(got[i].start, i == 0 || samples[i].angleDeg < samples[i - 1].angleDeg) << i;  // S, then wraps
  }
  std::cout << got.size() << " express samples in " << scanCount << " scans: angles within "
            << worstAngle << " deg, distances within " << worstDistance << " mm\n";
  EXPECT_LE(worstAngle, 1.0 / 16 + 1.0 / 128 + 1e-9);  // dθ's q3 rounding and ω's q6
  EXPECT_LE(worstDistance, 0.5 + 1e-9);                 // whole mm
}

// One capsule worked by hand from the field tables: ω = 90 degrees (q6 5760 = 0x1680) with
// S set, cabin 0 = distance1 1000 mm with dθ1 = +1/8 degree, distance2 2000 mm with dθ2 =
// -1/4 degree (5-bit two's complement 0b11110), the other 15 cabins empty; the next
// capsule starts at 100 degrees, so AngleDiff = 10 and sample k lies at 90 + 10 k / 32 - dθ.
TEST(Rplidar, AHandComputedExpressCapsuleDecodes) {
  std::uint8_t b[kRplidarCapsuleSize] = {};
  b[2] = 0x80;  // ω[7:0]
  b[3] = 0x96;  // S << 7 | ω[14:8]
  b[4] = 0xD0;  // distance1 << 1 | dθ1[4] = 2000 = 0x07D0
  b[5] = 0x07;
  b[6] = 0xA1;  // distance2 << 1 | dθ2[4] = 4001 = 0x0FA1
  b[7] = 0x0F;
  b[8] = 0xE1;  // dθ2[3:0] = 0xE << 4 | dθ1[3:0] = 0x1
  // checksum 0x80 ^ 0x96 ^ 0xD0 ^ 0x07 ^ 0xA1 ^ 0x0F ^ 0xE1 = 0x8E
  b[0] = 0xAE;  // sync1 0xA << 4 | checksum[3:0]
  b[1] = 0x58;  // sync2 0x5 << 4 | checksum[7:4]
  auto c = decodeRplidarCapsule(b);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->start);
  EXPECT_EQ(c->startAngleQ6, 5760);
  EXPECT_EQ(c->distanceMm[0], 1000);
  EXPECT_EQ(c->distanceMm[1], 2000);
  EXPECT_EQ(c->compensationQ3[0], 1);
  EXPECT_EQ(c->compensationQ3[1], -2);
  const auto s = rplidarCapsuleSamples(*c, 100 * 64);
  EXPECT_DOUBLE_EQ(s[0].angleDeg, 89.875);
  EXPECT_DOUBLE_EQ(s[1].angleDeg, 90.5625);  // 90 + 10/32 + 1/4
  EXPECT_DOUBLE_EQ(s[2].angleDeg, 90.625);
  EXPECT_DOUBLE_EQ(s[31].angleDeg, 99.6875);
  EXPECT_EQ(s[2].distanceMm, 0.0);  // no return
  // Encoding the decoded capsule gives the same bytes back.
  std::uint8_t again[kRplidarCapsuleSize];
  encodeRplidarCapsule(*c, again);
  EXPECT_TRUE(std::equal(b, b + kRplidarCapsuleSize, again));
  // Across the wrap: ω = 355, next 3 degrees: AngleDiff = 8, sample 31 at 362.75 = 2.75.
  RplidarCapsule w;
  w.startAngleQ6 = 355 * 64;
  EXPECT_DOUBLE_EQ(rplidarCapsuleSamples(w, 3 * 64)[31].angleDeg, 2.75);
  // A flipped bit fails the checksum; a wrong sync nibble fails the sync.
  b[40] ^= 0x10;
  EXPECT_FALSE(decodeRplidarCapsule(b).has_value());
  b[40] ^= 0x10;
  b[1] = 0x68;
  EXPECT_FALSE(decodeRplidarCapsule(b).has_value());
}

// A capsule with a broken checksum is counted and skipped (with the one before it, whose
// angles need its start), a lost byte costs a slide to the next sync, and the stream goes on.
TEST(Rplidar, ABadExpressChecksumIsCountedAndSkipped) {
  const auto scans = roverScans();
  const auto samples = clockwiseSamples(scans);
  std::vector<std::uint8_t> bytes = rplidarDescriptor(kRplidarCapsuleSize, true, RplidarType::ExpressCapsule);
  const std::size_t capsules = samples.size() / 32 - 1;
  for (std::size_t c = 0; c < capsules; ++c) {
    std::uint8_t b[kRplidarCapsuleSize];
    encodeRplidarCapsule(rplidarCapsuleFor(&samples[32 * c], samples[32 * (c + 1)].angleDeg, c == 0), b);
    if (c == 10) b[30] ^= 0x04;  // a bit flipped on the line
    bytes.insert(bytes.end(), b, b + kRplidarCapsuleSize);
  }
  bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(7 + 20 * kRplidarCapsuleSize + 5));  // a byte lost
  RplidarParser parser;
  auto out = parser.feed(bytes.data(), bytes.size());
  EXPECT_GE(parser.badCapsules(), 1u);
  EXPECT_LE(parser.badCapsules(), 2u);  // the flip, and at most the capsule cut by the lost byte
  EXPECT_GT(parser.skippedBytes(), 0u);
  // Capsules 9-10 and 19-21 are lost at most: 5 of them, 160 samples.
  std::size_t n = 0;
  for (const auto& s : out.scans) n += s.size();
  std::cout << parser.badCapsules() << " bad capsule(s), " << parser.skippedBytes()
            << " bytes skipped, " << n << " of " << 32 * (capsules - 1) << " samples decoded\n";
  EXPECT_GE(n + 5 * 32 + 32 * 12, 32 * (capsules - 1));  // and the scan in progress (< 12 capsules)
}

}  // namespace
}  // namespace traverse::sensors
