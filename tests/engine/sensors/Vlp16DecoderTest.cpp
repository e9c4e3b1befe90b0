// Vlp16Decoder on the real captures: every checked return is recomputed here from the raw
// bytes with the formulas of the VLP-16 user manual (ch. 9), independently of the decoder.
#include "sensors/Vlp16Decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "RawPcap.hpp"
#include "TestData.hpp"

namespace traverse::sensors {
namespace {

using test::RawDatagram;

const double kElevationDeg[16] = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};

std::vector<RawDatagram> dataPackets(const std::string& file) {
  std::vector<RawDatagram> out;
  for (auto& d : test::rawDatagrams(test::realData("velodyne/" + file))) {
    if (d.port == 2368 && d.payload.size() == 1206) out.push_back(std::move(d));
  }
  return out;
}

int rawAzimuth(const std::vector<std::uint8_t>& p, int block) {
  return p[block * 100 + 2] | p[block * 100 + 3] << 8;
}

// The manual's computation for a single-return VLP-16 packet.
struct Expected {
  Eigen::Vector3d xyz;
  double timeUs;
  int distanceRaw;
};
Expected manualDecode(const std::vector<std::uint8_t>& p, int block, int slot) {
  const int az = rawAzimuth(p, block);
  const int gap = block < 11 ? (rawAzimuth(p, block + 1) - az + 36000) % 36000
                             : (az - rawAzimuth(p, block - 1) + 36000) % 36000;
  const int firing = slot / 16, channel = slot % 16;
  // Second firing: half the gap; each channel a further 2.304 µs of the 110.592 µs block.
  const double inBlockUs = firing * 55.296 + channel * 2.304;
  const double alpha = (az + gap * inBlockUs / 110.592) * 0.01 * M_PI / 180.0;
  const double omega = kElevationDeg[channel] * M_PI / 180.0;
  const std::uint8_t* r = &p[static_cast<std::size_t>(block * 100 + 4 + slot * 3)];
  const int raw = r[0] | r[1] << 8;
  const double R = raw * 0.002;
  // Manual frame: X = R cosω sinα, Y = R cosω cosα (forward), Z = R sinω; ROS frame x = Y,
  // y = -X.
  return {{R * std::cos(omega) * std::cos(alpha), -R * std::cos(omega) * std::sin(alpha),
           R * std::sin(omega)},
          block * 110.592 + inBlockUs,
          raw};
}

TEST(Vlp16Decoder, MatchesTheManualOnRealPackets) {
  const auto packets = dataPackets("vlp16_gps_mrpt.pcap");
  ASSERT_EQ(packets.size(), 293u);
  Vlp16Decoder decoder;
  int checked = 0;
  for (std::size_t k : {0u, 57u, 146u, 292u}) {
    auto r = decoder.decodePacket(packets[k].payload.data(), packets[k].payload.size());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(decoder.model(), VelodyneModel::Vlp16);
    EXPECT_EQ(decoder.returnMode(), ReturnMode::Strongest);
    std::size_t nonZero = 0;
    for (int b = 0; b < 12; ++b) {
      for (int s = 0; s < 32; ++s) {
        const Expected e = manualDecode(packets[k].payload, b, s);
        if (e.distanceRaw == 0) continue;
        ++nonZero;
        if ((b * 32 + s) % 7 != 0) continue;  // a spread of blocks, firings and channels
        bool found = false;
        for (std::size_t i = 0; i < r->size(); ++i) {
          if (r->laserId[i] != s % 16 || std::abs(r->timeOffset[i] * 1e6 - e.timeUs) > 1e-3) {
            continue;
          }
          found = true;
          EXPECT_NEAR(r->xyz[i].x(), e.xyz.x(), 1e-4) << "packet " << k << " block " << b;
          EXPECT_NEAR(r->xyz[i].y(), e.xyz.y(), 1e-4) << "packet " << k << " block " << b;
          EXPECT_NEAR(r->xyz[i].z(), e.xyz.z(), 1e-4) << "packet " << k << " block " << b;
          EXPECT_NEAR(r->distance[i], e.distanceRaw * 0.002, 1e-5);
          EXPECT_EQ(r->returnType[i], ReturnType::Strongest);
          ++checked;
        }
        EXPECT_TRUE(found) << "packet " << k << " block " << b << " slot " << s;
      }
    }
    EXPECT_EQ(r->size(), nonZero) << "one point per non-zero return, none for zero distance";
  }
  EXPECT_GT(checked, 50);
}

TEST(Vlp16Decoder, EveryRingLiesOnItsCone) {
  Vlp16Decoder decoder;
  std::size_t points = 0;
  for (const auto& p : dataPackets("vlp16_gps_mrpt.pcap")) {
    auto r = decoder.decodePacket(p.payload.data(), p.payload.size());
    ASSERT_TRUE(r.ok());
    for (std::size_t i = 0; i < r->size(); ++i) {
      const auto& x = r->xyz[i];
      const double elev = std::atan2(x.z(), std::hypot(x.x(), x.y()));
      ASSERT_NEAR(elev, (-15.0 + 2.0 * r->ring[i]) * M_PI / 180.0, 1e-4);
      ASSERT_NEAR(elev, kElevationDeg[r->laserId[i]] * M_PI / 180.0, 1e-4);
      // The azimuth of the point is the firing azimuth (clockwise from +x).
      double az = -std::atan2(x.y(), x.x()) * 180.0 / M_PI;
      if (az < 0) az += 360.0;
      const double d = std::abs(az - r->azimuthDeg[i]);
      ASSERT_LT(std::min(d, 360.0 - d), 1e-2);
      ++points;
    }
  }
  EXPECT_GT(points, 50000u);
}

TEST(Vlp16Decoder, SweepsSplitAtTheCutAngle) {
  for (double cut : {0.0, 90.0}) {
    Vlp16DecoderConfig config;
    config.cutAngleDeg = cut;
    Vlp16Decoder decoder(config);
    std::vector<VelodyneSweep> sweeps;
    for (const auto& p : dataPackets("vlp16_gps_mrpt.pcap")) {
      auto done = decoder.addPacket(p.payload.data(), p.payload.size(), p.time);
      ASSERT_TRUE(done.ok());
      for (auto& s : *done) sweeps.push_back(std::move(s));
    }
    if (auto last = decoder.finish()) sweeps.push_back(std::move(*last));
    // 0.388 s at 600 rpm: 3.9 turns, so 4 or 5 sweeps with partial ends.
    ASSERT_GE(sweeps.size(), 4u);
    ASSERT_LE(sweeps.size(), 5u);
    for (std::size_t i = 1; i + 1 < sweeps.size(); ++i) {
      const auto& s = sweeps[i];
      EXPECT_NEAR(s.endTime - s.startTime, 0.1, 0.005) << "a full turn at 10 Hz";
      double rel0 = s.azimuthDeg.front() - cut;
      if (rel0 < 0) rel0 += 360;
      EXPECT_LT(rel0, 0.5) << "a sweep starts just past the cut angle";
      EXPECT_EQ(s.cloud.time.front(), 0.0f);
      EXPECT_TRUE(s.cloud.validate().ok());
      EXPECT_GT(s.cloud.size(), 15000u);
      EXPECT_NEAR(static_cast<double>(s.packets), 75.0, 2.0) << "4.8° per packet";
    }
  }
}

// A dual-return packet built from a real single-return one: block pairs carry the same
// azimuth; the odd block repeats the even one except for a few changed returns.
TEST(Vlp16Decoder, DualReturnPairsAndIdenticalMerge) {
  const auto packets = dataPackets("vlp16_gps_mrpt.pcap");
  std::vector<std::uint8_t> p = packets[10].payload;
  for (int b = 1; b < 12; b += 2) {
    std::copy(p.begin() + (b - 1) * 100, p.begin() + b * 100, p.begin() + b * 100);
  }
  p[1204] = 0x39;
  // Block 1 slot 0: a farther, weaker other return; block 3 slot 5: a stronger one.
  auto setReturn = [&](int block, int slot, int dist, int refl) {
    const auto at = static_cast<std::size_t>(block * 100 + 4 + slot * 3);
    p[at] = static_cast<std::uint8_t>(dist & 0xFF);
    p[at + 1] = static_cast<std::uint8_t>(dist >> 8);
    p[at + 2] = static_cast<std::uint8_t>(refl);
  };
  setReturn(0, 0, 2000, 80);
  setReturn(1, 0, 1500, 20);
  setReturn(2, 5, 3000, 10);
  setReturn(3, 5, 2500, 90);
  std::size_t nonZero = 0;
  for (int b = 0; b < 12; b += 2) {
    for (int s = 0; s < 32; ++s) {
      const auto at = static_cast<std::size_t>(b * 100 + 4 + s * 3);
      nonZero += (p[at] | p[at + 1] << 8) != 0;
    }
  }
  Vlp16Decoder decoder;
  auto r = decoder.decodePacket(p.data(), p.size());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(decoder.returnMode(), ReturnMode::Dual);
  EXPECT_EQ(r->size(), nonZero + 2) << "identical pairs once, the two differing pairs twice";
  int lastStrong = 0, firstWeak = 0, lastWeak = 0, firstStrong = 0;
  for (std::size_t i = 0; i < r->size(); ++i) {
    switch (r->returnType[i]) {
      case ReturnType::DualLastStrongest: ++lastStrong; EXPECT_NEAR(r->distance[i], 4.0, 1e-5); break;
      case ReturnType::DualFirstWeak: ++firstWeak; EXPECT_NEAR(r->distance[i], 3.0, 1e-5); break;
      case ReturnType::DualLastWeak: ++lastWeak; EXPECT_NEAR(r->distance[i], 6.0, 1e-5); break;
      case ReturnType::DualFirstStrongest: ++firstStrong; EXPECT_NEAR(r->distance[i], 5.0, 1e-5); break;
      case ReturnType::DualIdentical: break;
      default: ADD_FAILURE() << "single-return type in dual mode";
    }
  }
  EXPECT_EQ(lastStrong + firstWeak + lastWeak + firstStrong, 4);
  EXPECT_EQ(lastStrong * firstWeak * lastWeak * firstStrong, 1);
  // Pairs share one firing: block 2 fires 110.592 µs after block 0.
  for (std::size_t i = 0; i < r->size(); ++i) {
    if (r->returnType[i] == ReturnType::DualLastWeak) {
      EXPECT_NEAR(r->timeOffset[i] * 1e6, 110.592 + 5 * 2.304, 1e-3);
    }
  }
  Vlp16DecoderConfig keepBoth;
  keepBoth.mergeIdenticalDual = false;
  Vlp16Decoder both(keepBoth);
  auto r2 = both.decodePacket(p.data(), p.size());
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r2->size(), 2 * nonZero);
}

TEST(Vlp16Decoder, RejectsMalformedPackets) {
  const auto packets = dataPackets("vlp16_gps_mrpt.pcap");
  Vlp16Decoder decoder;
  auto p = packets[0].payload;
  EXPECT_EQ(decoder.decodePacket(p.data(), 1205).error().kind, ErrorKind::Format);
  EXPECT_EQ(decoder.decodePacket(nullptr, 0).error().kind, ErrorKind::Format);
  auto badFlag = p;
  badFlag[700] = 0x00;
  auto e = decoder.decodePacket(badFlag.data(), badFlag.size());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("block 7"), std::string::npos) << e.error().message;
  auto badAzimuth = p;
  badAzimuth[2] = 0xFF;
  badAzimuth[3] = 0xFF;
  EXPECT_EQ(decoder.decodePacket(badAzimuth.data(), p.size()).error().kind, ErrorKind::Format);
  auto product = p;
  product[1205] = 0x99;
  EXPECT_EQ(decoder.decodePacket(product.data(), p.size()).error().kind, ErrorKind::Unsupported);
  auto mode = p;
  mode[1204] = 0x10;
  EXPECT_EQ(decoder.decodePacket(mode.data(), p.size()).error().kind, ErrorKind::Unsupported);
  Vlp16DecoderConfig wrongCal;
  wrongCal.calibration = VelodyneCalibration::hdl32e();
  Vlp16Decoder mismatched(wrongCal);
  EXPECT_EQ(mismatched.decodePacket(p.data(), p.size()).error().kind, ErrorKind::Unsupported);
}

TEST(Vlp16Decoder, DetectsVlp16DespiteHdl32eProductId) {
  const auto rlu = dataPackets("vlp16_pid0x21_rlu.pcap");
  ASSERT_EQ(rlu.size(), 84u);
  EXPECT_EQ(rlu[0].payload[1205], 0x21);
  const auto hdl = dataPackets("hdl32e_mrpt.pcap");
  ASSERT_EQ(hdl.size(), 500u);
  EXPECT_EQ(hdl[0].payload[1205], 0x21);
  Vlp16Decoder a, b;
  for (std::size_t i = 0; i < 10; ++i) {
    ASSERT_TRUE(a.decodePacket(rlu[i].payload.data(), 1206).ok());
    EXPECT_EQ(a.model(), VelodyneModel::Vlp16) << "packet " << i;
    ASSERT_TRUE(b.decodePacket(hdl[i].payload.data(), 1206).ok());
    EXPECT_EQ(b.model(), VelodyneModel::Hdl32e) << "packet " << i;
  }
  // The header alone (no previous packet) decides by the block azimuth step.
  auto h1 = readDataPacketHeader(rlu[3].payload.data(), 1206);
  auto h2 = readDataPacketHeader(hdl[3].payload.data(), 1206);
  ASSERT_TRUE(h1.ok() && h2.ok());
  EXPECT_NEAR(h1->meanBlockStepDeg, 0.40, 0.02);
  EXPECT_NEAR(h2->meanBlockStepDeg, 0.15, 0.02);
  EXPECT_EQ(detectModel(*h1), VelodyneModel::Vlp16);
  EXPECT_EQ(detectModel(*h2), VelodyneModel::Hdl32e);
}

TEST(Vlp16Decoder, Hdl32eLasersLieOnTheirCones) {
  const auto hdl = dataPackets("hdl32e_mrpt.pcap");
  const auto table = VelodyneCalibration::hdl32e();
  Vlp16Decoder decoder;
  std::size_t points = 0;
  for (const auto& p : hdl) {
    auto r = decoder.decodePacket(p.payload.data(), 1206);
    ASSERT_TRUE(r.ok()) << r.error().message;
    for (std::size_t i = 0; i < r->size(); ++i) {
      const auto& x = r->xyz[i];
      ASSERT_NEAR(std::atan2(x.z(), std::hypot(x.x(), x.y())),
                  table.lasers[r->laserId[i]].vertCorrection, 1e-4);
      // HDL-32E: one firing of 32 lasers per 46.08 µs block, 1.152 µs apart.
      ASSERT_LT(r->timeOffset[i], 12 * 46.08e-6);
      ++points;
    }
  }
  EXPECT_GT(points, 100000u);
}

}  // namespace
}  // namespace traverse::sensors
