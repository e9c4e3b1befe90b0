// PcapReader, position packets and the whole-capture decode on the real captures, plus
// variants of them rewritten in memory (byte order, ns magic, snaplen, VLAN, fragments,
// truncation) to reach every branch with real packet contents.
#include "sensors/PcapReader.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "RawPcap.hpp"
#include "TestData.hpp"
#include "sensors/PcapInfo.hpp"
#include "sensors/VelodynePcap.hpp"

namespace traverse::sensors {
namespace {

std::string velo(const std::string& f) { return test::realData("velodyne/" + f); }

struct Counts {
  std::size_t data = 0, position = 0, truncated = 0;
  std::vector<double> times;
};
Counts count(PcapReader& r) {
  Counts c;
  while (auto d = r.next()) {
    if (d->dstPort == 2368 && d->size == 1206) ++c.data;
    if (d->dstPort == 8308 && d->size == 512) ++c.position;
    c.truncated += d->truncated;
    c.times.push_back(d->timeSec);
  }
  return c;
}

// Record offsets of a little-endian pcap.
std::vector<std::size_t> records(const std::vector<std::uint8_t>& b) {
  std::vector<std::size_t> at;
  for (std::size_t off = 24; off + 16 <= b.size(); off += 16 + test::rawLe32(&b[off + 8])) {
    at.push_back(off);
  }
  return at;
}

void put32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v, bool big) {
  for (int i = 0; i < 4; ++i) {
    b[at + static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(v >> (8 * (big ? 3 - i : i)));
  }
}

TEST(PcapReader, CountsPacketsOfTheRealCaptures) {
  struct Case {
    const char* file;
    std::size_t data, position;
  };
  for (const Case& c : {Case{"vlp16_gps_mrpt.pcap", 293, 57}, Case{"vlp16_pid0x21_rlu.pcap", 84, 16},
                        Case{"hdl32e_mrpt.pcap", 500, 0}}) {
    auto r = PcapReader::open(velo(c.file));
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Counts n = count(*r);
    EXPECT_EQ(n.data, c.data) << c.file;
    EXPECT_EQ(n.position, c.position) << c.file;
    EXPECT_EQ(n.truncated, 0u) << c.file;
    EXPECT_TRUE(r->stats().stopReason.empty()) << c.file;
    EXPECT_TRUE(r->warnings().empty()) << c.file;
  }
  auto hdl = PcapReader::open(velo("hdl32e_mrpt.pcap"));
  EXPECT_EQ(hdl->snapLength(), 1600u);
}

TEST(PcapReader, ReadsBigEndianAndNanosecondFiles) {
  const auto orig = test::fileBytes(velo("vlp16_gps_mrpt.pcap"));
  auto ref = PcapReader::fromMemory(orig, "ref");
  ASSERT_TRUE(ref.ok());
  const Counts want = count(*ref);
  for (bool big : {false, true}) {
    for (bool nano : {false, true}) {
      auto b = orig;
      put32(b, 0, nano ? 0xA1B23C4D : 0xA1B2C3D4, big);
      b[4] = big ? 0 : 2, b[5] = big ? 2 : 0, b[6] = big ? 0 : 4, b[7] = big ? 4 : 0;
      for (std::size_t i : {16u, 20u}) put32(b, i, test::rawLe32(&orig[i]), big);
      for (std::size_t at : records(orig)) {
        for (std::size_t f = 0; f < 4; ++f) {
          std::uint32_t v = test::rawLe32(&orig[at + 4 * f]);
          if (f == 1 && nano) v *= 1000;
          put32(b, at + 4 * f, v, big);
        }
      }
      auto r = PcapReader::fromMemory(b, "variant");
      ASSERT_TRUE(r.ok()) << r.error().message;
      EXPECT_EQ(r->byteSwapped(), big);
      EXPECT_EQ(r->nanosecond(), nano);
      const Counts got = count(*r);
      EXPECT_EQ(got.data, 293u);
      EXPECT_EQ(got.position, 57u);
      ASSERT_EQ(got.times.size(), want.times.size());
      for (std::size_t i = 0; i < got.times.size(); ++i) {
        ASSERT_NEAR(got.times[i], want.times[i], 1e-7);
      }
    }
  }
}

TEST(PcapReader, FlagsPayloadsCutBySnaplen) {
  auto b = test::fileBytes(velo("vlp16_gps_mrpt.pcap"));
  // Rewrite as a capture with snaplen 600: each record keeps its first 600 bytes.
  std::vector<std::uint8_t> out(b.begin(), b.begin() + 24);
  put32(out, 16, 600, false);
  for (std::size_t at : records(b)) {
    const std::uint32_t incl = test::rawLe32(&b[at + 8]);
    const std::uint32_t keep = std::min<std::uint32_t>(incl, 600);
    out.insert(out.end(), b.begin() + static_cast<long>(at),
               b.begin() + static_cast<long>(at + 16 + keep));
    put32(out, out.size() - keep - 8, keep, false);
  }
  auto r = PcapReader::fromMemory(out, "snap.pcap");
  ASSERT_TRUE(r.ok());
  const Counts c = count(*r);
  EXPECT_EQ(c.data, 0u);
  EXPECT_EQ(c.position, 57u) << "512-byte payloads fit in 600 bytes";
  EXPECT_EQ(c.truncated, 293u);
  ASSERT_EQ(r->warnings().size(), 1u);
  EXPECT_NE(r->warnings()[0].find("293 UDP payloads were cut short"), std::string::npos);
  auto cap = decodeVelodynePcap(out, "snap.pcap");
  ASSERT_TRUE(cap.ok());
  EXPECT_EQ(cap->dataPackets, 0u);
  EXPECT_EQ(cap->otherDatagrams, 293u);
}

TEST(PcapReader, SkipsVlanTagsAndFragments) {
  const auto b = test::fileBytes(velo("vlp16_gps_mrpt.pcap"));
  const auto at = records(b);
  std::vector<std::uint8_t> out(b.begin(), b.begin() + 24);
  for (std::size_t k = 0; k < at.size(); ++k) {
    const std::uint32_t incl = test::rawLe32(&b[at[k] + 8]);
    std::vector<std::uint8_t> rec(b.begin() + static_cast<long>(at[k]),
                                  b.begin() + static_cast<long>(at[k] + 16 + incl));
    if (k % 3 == 0) {  // 802.1Q tag after the MAC addresses
      const std::uint8_t tag[4] = {0x81, 0x00, 0x00, 0x05};
      rec.insert(rec.begin() + 16 + 12, tag, tag + 4);
      put32(rec, 8, incl + 4, false);
      put32(rec, 12, test::rawLe32(&rec[12]) + 4, false);
    } else if (k % 10 == 1) {  // "more fragments" flag
      rec[16 + 14 + 6] |= 0x20;
    }
    out.insert(out.end(), rec.begin(), rec.end());
  }
  auto r = PcapReader::fromMemory(out, "vlan.pcap");
  ASSERT_TRUE(r.ok());
  const Counts c = count(*r);
  std::size_t fragments = 0;
  for (std::size_t k = 0; k < at.size(); ++k) fragments += (k % 3 != 0 && k % 10 == 1);
  EXPECT_EQ(r->stats().fragments, fragments);
  EXPECT_EQ(c.data + c.position, 350u - fragments);
  EXPECT_NE(r->warnings().at(0).find("IPv4 fragments skipped"), std::string::npos);
}

TEST(PcapReader, TruncatedAndCorruptFilesReadWhatIsReadable) {
  const auto b = test::fileBytes(velo("vlp16_gps_mrpt.pcap"));
  const auto at = records(b);
  std::vector<std::uint8_t> cut(b.begin(), b.begin() + static_cast<long>(at[100] + 700));
  auto r = PcapReader::fromMemory(cut, "cut.pcap");
  ASSERT_TRUE(r.ok());
  const Counts c = count(*r);
  EXPECT_EQ(c.data + c.position, 100u);
  EXPECT_TRUE(r->stats().truncatedFile);
  auto cap = decodeVelodynePcap(cut, "cut.pcap");
  ASSERT_TRUE(cap.ok());
  EXPECT_FALSE(cap->warnings.empty());
  EXPECT_NE(cap->warnings.back().find("cut.pcap: reading stopped early"), std::string::npos);

  auto corrupt = b;
  put32(corrupt, at[50] + 8, 0x7FFFFFFF, false);  // absurd record length
  auto r2 = PcapReader::fromMemory(corrupt, "bad.pcap");
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(count(*r2).times.size(), 50u);
  EXPECT_NE(r2->stats().stopReason.find("claims"), std::string::npos);

  EXPECT_EQ(PcapReader::fromMemory({1, 2, 3}, "x").error().kind, ErrorKind::Format);
  std::vector<std::uint8_t> ng(b.begin(), b.begin() + 24);
  put32(ng, 0, 0x0A0D0D0A, false);
  EXPECT_EQ(PcapReader::fromMemory(ng, "x.pcapng").error().kind, ErrorKind::Unsupported);
  EXPECT_EQ(PcapReader::open("/nonexistent.pcap").error().kind, ErrorKind::Io);
}

TEST(VelodynePcap, GpsCaptureDecodesPositionsAndSweeps) {
  auto cap = decodeVelodynePcap(velo("vlp16_gps_mrpt.pcap"));
  ASSERT_TRUE(cap.ok()) << cap.error().message;
  EXPECT_EQ(cap->dataPackets, 293u);
  EXPECT_EQ(cap->positionPackets, 57u);
  EXPECT_EQ(cap->badPackets, 0u);
  EXPECT_EQ(cap->model, VelodyneModel::Vlp16);
  EXPECT_EQ(cap->returnMode, ReturnMode::Strongest);
  EXPECT_NEAR(cap->revolutions, 3.9, 0.15);
  EXPECT_NEAR(cap->lastTime - cap->firstTime, 0.388, 0.002);
  ASSERT_FALSE(cap->positions.empty());
  const auto& p = cap->positions.front();
  ASSERT_TRUE(p.rmc.has_value()) << p.nmea;
  EXPECT_EQ(p.nmea.rfind("$GPRMC,081802.00,A,3649.7478558,N,00224.4542928,W", 0), 0u) << p.nmea;
  EXPECT_TRUE(p.rmc->valid);
  EXPECT_NEAR(p.rmc->latitudeDeg, 36.0 + 49.7478558 / 60.0, 1e-9);
  EXPECT_NEAR(p.rmc->longitudeDeg, -(2.0 + 24.4542928 / 60.0), 1e-9);
  EXPECT_NEAR(p.rmc->utcSecondsOfDay, 8 * 3600 + 18 * 60 + 2.0, 1e-6);
  EXPECT_EQ(p.rmc->year, 2016);
  EXPECT_EQ(p.rmc->month, 1);
  EXPECT_EQ(p.rmc->day, 21);
  // The position packet timestamp (µs past the hour) agrees with the NMEA minute/second.
  EXPECT_NEAR(p.timestampUs * 1e-6, 18 * 60 + 2.0, 1.5);
  std::size_t points = 0;
  for (const auto& s : cap->sweeps) points += s.cloud.size();
  EXPECT_GT(points, 70000u);
}

TEST(VelodynePcap, NmeaParserChecksAndRejects) {
  auto ok = parseNmeaRmc("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A");
  ASSERT_TRUE(ok.ok());
  EXPECT_TRUE(ok->checksumOk);
  EXPECT_NEAR(ok->latitudeDeg, 48.1173, 1e-4);
  EXPECT_NEAR(ok->longitudeDeg, 11.516667, 1e-5);
  EXPECT_EQ(ok->year, 1994);
  auto badSum = parseNmeaRmc("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*00");
  ASSERT_TRUE(badSum.ok());
  EXPECT_FALSE(badSum->checksumOk);
  EXPECT_FALSE(parseNmeaRmc("$GPGGA,123519,4807.038,N").ok());
  EXPECT_FALSE(parseNmeaRmc("$GPRMC,1").ok());
  EXPECT_FALSE(decodePositionPacket(nullptr, 511).ok());
}

TEST(VelodynePcap, DescribesCaptures) {
  auto text = describePcap(velo("vlp16_gps_mrpt.pcap"));
  ASSERT_TRUE(text.ok()) << text.error().message;
  for (const char* want : {"Data packets:     293", "Position packets: 57", "VLP-16 (product id 0x22)",
                           "Return mode:      strongest", "Start:            2016-01-21 08:18",
                           "$GPRMC,081802.00,A,3649.7478558,N,00224.4542928,W"}) {
    EXPECT_NE(text->find(want), std::string::npos) << want << "\n" << *text;
  }
  auto rlu = describePcap(velo("vlp16_pid0x21_rlu.pcap"));
  ASSERT_TRUE(rlu.ok());
  EXPECT_NE(rlu->find("Data packets:     84"), std::string::npos) << *rlu;
  EXPECT_NE(rlu->find("Position packets: 16"), std::string::npos) << *rlu;
  EXPECT_NE(rlu->find("VLP-16 (product id 0x21)"), std::string::npos) << *rlu;
  auto hdl = describePcap(velo("hdl32e_mrpt.pcap"));
  ASSERT_TRUE(hdl.ok());
  EXPECT_NE(hdl->find("HDL-32E (product id 0x21)"), std::string::npos) << *hdl;
  EXPECT_FALSE(describePcap("/nonexistent.pcap").ok());
}

}  // namespace
}  // namespace traverse::sensors
