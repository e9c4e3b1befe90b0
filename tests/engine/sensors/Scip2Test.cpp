// Hokuyo SCIP 2.0 (sensors/Scip2.hpp) on a real session: a URG-04LX's replies to VV, PP, II,
// BM, CR and GD as logged from its serial port (../shared/data/real/devices/, PROVENANCE.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>

#include "TestData.hpp"
#include "sensors/Scip2.hpp"

namespace traverse::sensors {
namespace {

// The Flexiport log: records of u32 BE seconds, u32 BE microseconds, u32 BE length, bytes.
std::vector<std::uint8_t> sessionBytes() {
  std::ifstream in(test::realData("devices/urg04lx_scip2_session_hokuyoaist.logr"), std::ios::binary);
  std::vector<std::uint8_t> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::uint8_t> out;
  auto be = [&](std::size_t at) {
    return static_cast<std::uint32_t>(file[at]) << 24 | file[at + 1] << 16 | file[at + 2] << 8 |
           file[at + 3];
  };
  std::size_t i = 0, records = 0;
  while (i + 12 <= file.size()) {
    const std::uint32_t n = be(i + 8);
    EXPECT_LE(i + 12 + n, file.size());
    out.insert(out.end(), file.begin() + static_cast<std::ptrdiff_t>(i + 12),
               file.begin() + static_cast<std::ptrdiff_t>(i + 12 + n));
    i += 12 + n;
    ++records;
  }
  EXPECT_EQ(records, 3222u);
  return out;
}

std::vector<ScipReply> parseAll(const std::vector<std::uint8_t>& bytes, ScipParser& parser) {
  std::vector<ScipReply> out;
  for (std::uint8_t b : bytes) {  // byte by byte, as the serial log delivered them
    auto r = parser.feed(&b, 1);
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

TEST(Scip2, RealUrg04lxSessionDecodesByteExact) {
  const auto bytes = sessionBytes();
  ScipParser parser;
  const auto replies = parseAll(bytes, parser);
  EXPECT_EQ(parser.checksumErrors(), 0u);
  std::vector<std::string> echoes;
  for (const auto& r : replies) {
    echoes.push_back(r.echo);
    EXPECT_TRUE(r.checksumOk) << r.echo;
  }
  // The session's replies (the log repeats the identification after CR).
  ASSERT_GE(echoes.size(), 6u);
  EXPECT_EQ(std::count(echoes.begin(), echoes.end(), "GD0044072501"), 1);

  std::map<std::string, std::string> pp, vv;
  std::vector<std::string> times;
  const ScipReply* gd = nullptr;
  for (const auto& r : replies) {
    if (r.echo == "PP") pp = *scipKeyValues(r);
    if (r.echo == "VV") vv = *scipKeyValues(r);
    if (r.echo == "II") times.push_back(scipKeyValues(r)->at("TIME"));
    if (r.echo == "BM") {
      EXPECT_EQ(r.status, "02");  // the laser is already on
    }
    if (r.echo == "CR00") {
      EXPECT_EQ(r.status, "03");
    }
    if (r.echo == "GD0044072501") gd = &r;
  }
  EXPECT_EQ(vv["PROT"], "SCIP 2.0");
  EXPECT_EQ(vv["SERI"], "H0706400");
  EXPECT_EQ(vv["FIRM"], "3.1.04(02/Aug./2007)");
  EXPECT_EQ(pp["DMIN"], "20");
  EXPECT_EQ(pp["DMAX"], "5600");
  EXPECT_EQ(pp["ARES"], "1024");
  EXPECT_EQ(pp["AMIN"], "44");
  EXPECT_EQ(pp["AMAX"], "725");
  EXPECT_EQ(pp["AFRT"], "384");
  EXPECT_EQ(pp["SCAN"], "600");
  ASSERT_FALSE(times.empty());
  EXPECT_EQ(times.back(), "6A55F8");  // hex ms, just before the scan's stamp

  ASSERT_NE(gd, nullptr);
  auto scan = decodeScan(*gd);
  ASSERT_TRUE(scan.ok()) << scan.error().message;
  EXPECT_EQ(scan->startStep, 44);
  EXPECT_EQ(scan->endStep, 725);
  EXPECT_EQ(scan->cluster, 1);
  EXPECT_EQ(scan->timestamp, 6968830u);
  EXPECT_EQ(std::strtoul(times.back().c_str(), nullptr, 16), 6968824u);
  ASSERT_EQ(scan->ranges.size(), 682u);
  EXPECT_EQ(std::vector<std::uint32_t>(scan->ranges.begin(), scan->ranges.begin() + 5),
            (std::vector<std::uint32_t>{392, 392, 391, 385, 381}));
  EXPECT_EQ(scan->ranges[384 - 44], 4152u);  // the front step
  EXPECT_EQ(std::count_if(scan->ranges.begin(), scan->ranges.end(),
                          [](std::uint32_t r) { return r < 20; }),
            101);

  // Re-encoding the decoded scan gives back the sensor's data characters, line for line.
  std::string data;
  for (auto r : scan->ranges) data += scipEncode(r, 3);
  std::string sent;
  for (std::size_t i = 1; i < gd->lines.size(); ++i) sent += gd->lines[i];
  EXPECT_EQ(data, sent);
  for (std::size_t i = 1; i < gd->lines.size(); ++i) EXPECT_LE(gd->lines[i].size(), 64u);
}

// Any one byte of the scan's data changed: its line's checksum fails, the reply is counted
// and decodeScan drops the scan; the next reply parses again.
TEST(Scip2, ABadChecksumIsCountedAndTheScanDropped) {
  auto bytes = sessionBytes();
  const std::string text(bytes.begin(), bytes.end());
  const auto at = text.find("GD0044072501\n");
  ASSERT_NE(at, std::string::npos);
  const std::size_t dataByte = at + 13 + 4 + 6 + 10;  // echo, status, timestamp, into data
  std::size_t dropped = 0;
  for (int delta : {1, 7, 33}) {
    auto damaged = bytes;
    damaged[dataByte] = static_cast<std::uint8_t>(0x30 + (damaged[dataByte] - 0x30 + delta) % 64);
    const std::string tail = "VV\n00P\nVEND:x;" + std::string(1, scipChecksum("VEND:x")) + "\n\n";
    damaged.insert(damaged.end(), tail.begin(), tail.end());
    ScipParser parser;
    const auto replies = parseAll(damaged, parser);
    EXPECT_EQ(parser.checksumErrors(), 1u);
    for (const auto& r : replies) {
      if (r.echo != "GD0044072501") continue;
      EXPECT_FALSE(r.checksumOk);
      EXPECT_FALSE(decodeScan(r).ok());
      ++dropped;
    }
    EXPECT_EQ(replies.back().echo, "VV");
    EXPECT_TRUE(replies.back().checksumOk);
  }
  EXPECT_EQ(dropped, 3u);
}

// MD (2-character-free 3-char) and MS (2-character) and ME (range + intensity) replies as a
// UTM-30LX sends them, built with the encoder, decode to the values put in.
TEST(Scip2, EncodingsAndContinuousScans) {
  EXPECT_EQ(scipEncode(5432, 3), std::string("1Dh"));  // SCIP 2.0 spec's example
  EXPECT_EQ(scipEncode(1234, 2), std::string("CB"));
  std::uint32_t v = 0;
  ASSERT_TRUE(scipDecode("1Dh", 0, 3, v));
  EXPECT_EQ(v, 5432u);
  for (const std::string cmd : {"MD", "MS", "ME"}) {
    const int width = cmd == "MS" ? 2 : 3;
    std::vector<std::uint32_t> ranges, intensity;
    std::string data;
    for (int i = 0; i <= 1080; ++i) {
      ranges.push_back(static_cast<std::uint32_t>((i * 37) % (width == 2 ? 4095 : 60000)));
      intensity.push_back(static_cast<std::uint32_t>(i * 11 % 4000));
      data += scipEncode(ranges.back(), width);
      if (cmd == "ME") data += scipEncode(intensity.back(), width);
    }
    std::string reply = cmd + "0000108001000\n" + scipLine("99") + "\n" +
                        scipLine(scipEncode(123456, 4)) + "\n";
    for (std::size_t i = 0; i < data.size(); i += 64) reply += scipLine(data.substr(i, 64)) + "\n";
    reply += "\n";
    ScipParser parser;
    auto replies = parser.feed(reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size());
    ASSERT_EQ(replies.size(), 1u);
    auto scan = decodeScan(replies[0]);
    ASSERT_TRUE(scan.ok()) << cmd << ": " << scan.error().message;
    EXPECT_EQ(scan->timestamp, 123456u);
    EXPECT_EQ(scan->ranges, ranges);
    if (cmd == "ME") {
      EXPECT_EQ(scan->intensities, intensity);
    }
  }
}

}  // namespace
}  // namespace traverse::sensors
