// Vlp16Encoder: real VLP-16 packets re-encoded from their own fields come out byte for
// byte, and encoded sequences decode back to the ranges, azimuths and times put in.
#include "sensors/Vlp16Encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "RawPcap.hpp"
#include "TestData.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::sensors {
namespace {

std::uint16_t le16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | p[1] << 8); }

TEST(Vlp16Encoder, ReencodesRealPacketsByteForByte) {
  std::size_t checked = 0;
  for (const auto& d : test::rawDatagrams(test::realData("velodyne/vlp16_gps_mrpt.pcap"))) {
    if (d.port != 2368 || d.payload.size() != 1206) continue;
    const std::uint8_t* p = d.payload.data();
    if (p[1204] != 0x37 || p[1205] != 0x22) continue;  // single-return VLP-16 packets
    std::vector<Vlp16FiringSequence> seqs(24);
    for (std::size_t s = 0; s < 24; ++s) {
      const std::uint8_t* block = p + (s / 2) * 100;
      seqs[s].azimuthDeg = le16(block + 2) * 0.01;
      for (std::size_t c = 0; c < 16; ++c) {
        const std::uint8_t* slot = block + 4 + ((s % 2) * 16 + c) * 3;
        seqs[s].distance[c] = le16(slot);
        seqs[s].reflectivity[c] = slot[2];
      }
    }
    const std::uint32_t us = p[1200] | p[1201] << 8 | p[1202] << 16 |
                             static_cast<std::uint32_t>(p[1203]) << 24;
    const double stamp = 7.0 * 3600.0 + us * 1e-6;  // any hour
    const auto packets = encodeVlp16Packets(seqs, stamp);
    ASSERT_EQ(packets.size(), 1u);
    ASSERT_TRUE(std::equal(packets[0].data.begin(), packets[0].data.end(), d.payload.begin()))
        << "packet " << checked;
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

TEST(Vlp16Encoder, DecodesBackToTheFiringsPutIn) {
  // Two packets and a padded third: 60 sequences stepping 0.2 deg from 359.0 deg (wrapping).
  std::vector<Vlp16FiringSequence> seqs(60);
  for (std::size_t s = 0; s < seqs.size(); ++s) {
    seqs[s].azimuthDeg = 359.0 + 0.2 * static_cast<double>(s);
    for (std::size_t c = 0; c < 16; ++c) {
      if ((s + c) % 7 == 0) continue;  // no return
      seqs[s].distance[c] = static_cast<std::uint16_t>(500 + 37 * s + 11 * c);
      seqs[s].reflectivity[c] = static_cast<std::uint8_t>((s * 16 + c) % 256);
    }
  }
  const double first = 1486465301.25;
  const auto packets = encodeVlp16Packets(seqs, first);
  ASSERT_EQ(packets.size(), 3u);
  EXPECT_NEAR(packets[1].stamp - first, 24 * 55.296e-6, 1e-6);  // double at 1.5e9 s
  Vlp16Decoder decoder;
  std::size_t n = 0;
  for (std::size_t p = 0; p < packets.size(); ++p) {
    auto r = decoder.decodePacket(packets[p].data.data(), packets[p].data.size());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(decoder.model(), VelodyneModel::Vlp16);
    EXPECT_EQ(decoder.returnMode(), ReturnMode::Strongest);
    const auto header = readDataPacketHeader(packets[p].data.data(), 1206);
    EXPECT_EQ(header->timestampUs,
              static_cast<std::uint32_t>(std::llround(std::fmod(packets[p].stamp, 3600) * 1e6)));
    for (std::size_t i = 0; i < r->size(); ++i, ++n) {
      // The decoder gives returns in firing order: find the slot the test put in.
      const double t = packets[p].stamp + r->timeOffset[i] - first;
      const auto c = static_cast<std::size_t>(r->laserId[i]);
      const auto s = 24 * p + static_cast<std::size_t>(
                                  std::lround((r->timeOffset[i] - c * 2.304e-6) / 55.296e-6));
      ASSERT_LT(s, seqs.size());
      ASSERT_NE(seqs[s].distance[c], 0);
      EXPECT_NEAR(r->distance[i], seqs[s].distance[c] * 0.002, 1e-6);
      EXPECT_EQ(r->intensity[i], seqs[s].reflectivity[c]);
      EXPECT_NEAR(t, s * 55.296e-6 + c * 2.304e-6, 5e-7);
      const double az = std::fmod(seqs[s].azimuthDeg + 0.2 * c * 2.304 / 55.296, 360.0);
      EXPECT_NEAR(r->azimuthDeg[i], az, 1e-3);
    }
  }
  std::size_t expected = 0;
  for (const auto& s : seqs) {
    for (auto d : s.distance) expected += d != 0 ? 1 : 0;
  }
  EXPECT_EQ(n, expected);
}

TEST(Vlp16Encoder, SequencesFromACloudRejectWhatFitsNoSlot) {
  EXPECT_EQ(vlp16ChannelOfRing(0), 0);    // -15 deg
  EXPECT_EQ(vlp16ChannelOfRing(8), 1);    // +1 deg
  EXPECT_EQ(vlp16ChannelOfRing(7), 14);   // -1 deg
  EXPECT_EQ(vlp16ChannelOfRing(15), 15);  // +15 deg
  EXPECT_EQ(vlp16ChannelOfRing(16), -1);
  PointCloud cloud;
  cloud.setFields(kIntensity | kRing | kTime);
  cloud.positions = {Eigen::Vector3f(3.0f, 4.0f, 0.0f)};
  cloud.intensity = {42.0f};
  cloud.ring = {8};
  cloud.time = {static_cast<float>(3 * 55.296e-6 + 1 * 2.304e-6)};
  auto seqs = vlp16SequencesFromCloud(cloud, 10, 0.0, 0.2);
  ASSERT_TRUE(seqs.ok()) << seqs.error().message;
  EXPECT_EQ((*seqs)[3].distance[1], 2500);  // 5 m in 2 mm units
  EXPECT_EQ((*seqs)[3].reflectivity[1], 42);
  EXPECT_NEAR((*seqs)[3].azimuthDeg, 0.6, 1e-12);
  cloud.time = {static_cast<float>(3 * 55.296e-6 + 1.2e-6)};  // between two firings
  EXPECT_FALSE(vlp16SequencesFromCloud(cloud, 10, 0.0, 0.2).ok());
  cloud.time = {static_cast<float>(12 * 55.296e-6 + 2.304e-6)};
  const auto outside = vlp16SequencesFromCloud(cloud, 10, 0.0, 0.2);
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.error().message.find("point 0"), std::string::npos);
  cloud.positions.push_back(cloud.positions[0]);
  cloud.intensity.push_back(1.0f);
  cloud.ring.push_back(8);
  cloud.time = {static_cast<float>(2.304e-6), static_cast<float>(2.304e-6)};
  EXPECT_FALSE(vlp16SequencesFromCloud(cloud, 10, 0.0, 0.2).ok());  // one slot, two points
}

}  // namespace
}  // namespace traverse::sensors
