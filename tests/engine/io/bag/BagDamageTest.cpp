// Damaged bags: cut files, garbage in the middle, missing index. Open must succeed (or fail
// with a clear sentence when nothing is readable), keep every message before the damage,
// and never crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <random>

#include "BagTestUtil.hpp"
#include "TestData.hpp"
#include "io/bag/BagInfoFormat.hpp"

namespace traverse {
namespace {

using test::readAll;

std::vector<test::StoredMessage> original(const std::string& name) {
  auto r = BagReader::open(test::realData("rosbag/" + name));
  EXPECT_TRUE(r.ok());
  return readAll(*r);
}

// Independent count of the message records that end before `cut` in an uncompressed bag:
// walks records (and the records inside chunks) by their length fields only.
std::size_t messagesBefore(const std::vector<std::uint8_t>& b, std::size_t cut) {
  auto u32 = [&](std::size_t p) { std::uint32_t v; std::memcpy(&v, &b[p], 4); return v; };
  auto opOf = [&](std::size_t p, std::uint32_t hl) {
    for (std::size_t i = p; i + 4 <= p + hl;) {
      const std::uint32_t fl = u32(i);
      if (fl == 4 && std::memcmp(&b[i + 4], "op=", 3) == 0) return b[i + 7];
      i += 4 + fl;
    }
    return std::uint8_t{0};
  };
  std::size_t n = 0;
  std::function<void(std::size_t, std::size_t)> walk = [&](std::size_t p, std::size_t end) {
    while (p + 8 <= end) {
      const std::uint32_t hl = u32(p);
      const std::uint8_t op = opOf(p + 4, hl);
      const std::size_t data = p + 4 + hl + 4, len = u32(p + 4 + hl);
      if (op == 0x05) walk(data, std::min(end, data + len));
      if (op == 0x02 && data + len <= cut) ++n;
      p = data + len;
    }
  };
  walk(13, std::min(cut, b.size()));
  return n;
}

TEST(BagDamage, TruncatedUncompressedBagKeepsEverythingBeforeTheCut) {
  const std::string name = "turtlesim_uncompressed_rosbagjs.bag";
  const auto full = original(name);
  const auto bytes = test::fileBytes(test::realData("rosbag/" + name));
  for (double f : {0.02, 0.3, 0.5, 0.77, 0.999}) {
    const std::size_t cut = static_cast<std::size_t>(f * bytes.size());
    std::vector<std::uint8_t> head(bytes.begin(), bytes.begin() + cut);
    std::vector<std::string> warned;
    Progress progress({}, [&](const std::string& w) { warned.push_back(w); });
    auto r = BagReader::openMemory(head, "cut.bag", progress);
    ASSERT_TRUE(r.ok()) << f << ": " << r.error().message;
    EXPECT_FALSE(r->info().indexed);
    ASSERT_FALSE(warned.empty());
    EXPECT_EQ(warned, r->info().warnings);
    const auto got = readAll(*r);
    EXPECT_EQ(got.size(), messagesBefore(bytes, cut)) << "cut at " << cut;
    EXPECT_TRUE(test::isSubsequence(got, full));
  }
}

TEST(BagDamage, TruncatedCompressedBagsNeverCrash) {
  for (const char* name : {"turtlesim_lz4_rosbagjs.bag", "turtlesim_bz2_rosbagjs.bag"}) {
    const auto full = original(name);
    const auto bytes = test::fileBytes(test::realData(std::string("rosbag/") + name));
    for (double f : {0.01, 0.25, 0.6, 0.95}) {
      std::vector<std::uint8_t> head(bytes.begin(), bytes.begin() + static_cast<long>(f * bytes.size()));
      auto r = BagReader::openMemory(head, "cut.bag");
      if (!r.ok()) {
        // Only acceptable when nothing at all is readable; the sentence says so.
        EXPECT_NE(r.error().message.find("no readable record"), std::string::npos);
        continue;
      }
      const auto got = readAll(*r);
      EXPECT_TRUE(test::isSubsequence(got, full));
      // lz4 frames are decodable block by block: a late cut keeps most messages.
      if (std::string(name).find("lz4") != std::string::npos && f > 0.5) {
        EXPECT_GT(got.size(), full.size() / 3);
      }
    }
  }
}

TEST(BagDamage, GarbageInTheMiddleOfAnIndexedBag) {
  const std::string name = "psenscan_laserscan_pilz.bag";
  const auto full = original(name);
  auto bytes = test::fileBytes(test::realData("rosbag/" + name));
  std::mt19937 rng(7);
  const std::size_t at = bytes.size() / 3;
  for (std::size_t i = at; i < at + 3000; ++i) bytes[i] = static_cast<std::uint8_t>(rng());
  auto r = BagReader::openMemory(bytes, "garbage.bag");
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::vector<std::string> warned;
  Progress progress({}, [&](const std::string& w) { warned.push_back(w); });
  const auto got = readAll(*r, {}, progress);
  EXPECT_LT(got.size(), full.size());
  EXPECT_GT(got.size(), full.size() - 10);  // a LaserScan is ~2 KB: ~2-3 hit
  EXPECT_FALSE(warned.empty());
  // Records whose headers were hit are skipped; a payload that was hit cannot be detected
  // (bag v2.0 has no checksums), so compare by topic and time and allow 2 changed payloads.
  auto keys = [](std::vector<test::StoredMessage> v) {
    for (auto& m : v) m.bytes.clear();
    return v;
  };
  EXPECT_TRUE(test::isSubsequence(keys(got), keys(full)));
  std::size_t changed = 0;
  for (const auto& m : got) changed += std::find(full.begin(), full.end(), m) == full.end();
  EXPECT_LE(changed, 2u);
}

TEST(BagDamage, GarbageAndNoIndexIsScannedWithResync) {
  const std::string name = "turtlesim_uncompressed_rosbagjs.bag";
  const auto full = original(name);
  auto bytes = test::fileBytes(test::realData("rosbag/" + name));
  // Zero index_pos (first field after op in the header? find it by name instead).
  const char key[] = "index_pos=";
  auto it = std::search(bytes.begin(), bytes.begin() + 4096, key, key + 10);
  ASSERT_NE(it, bytes.begin() + 4096);
  std::fill(it + 10, it + 18, 0);
  std::mt19937 rng(11);
  for (std::size_t i = 300000; i < 310000; ++i) bytes[i] = static_cast<std::uint8_t>(rng());
  auto r = BagReader::openMemory(bytes, "garbage.bag");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_FALSE(r->info().indexed);
  EXPECT_GE(r->info().warnings.size(), 2u);  // index missing + damaged records
  const auto got = readAll(*r);
  EXPECT_TRUE(test::isSubsequence(got, full));
  EXPECT_GT(got.size(), full.size() - 200);  // 10 kB of ~100-byte messages lost, no more
  EXPECT_LT(got.size(), full.size());
}

TEST(BagDamage, ReindexRepairsATruncatedBag) {
  const std::string dir = test::scratchDir();
  auto bytes = test::fileBytes(test::realData("rosbag/psenscan_laserscan_pilz.bag"));
  bytes.resize(bytes.size() * 7 / 10);
  test::writeBytes(dir + "/cut.bag", bytes);
  auto damaged = BagReader::open(dir + "/cut.bag");
  ASSERT_TRUE(damaged.ok());
  const auto recovered = readAll(*damaged);
  ASSERT_GT(recovered.size(), 300u);
  ASSERT_TRUE(reindexBag(dir + "/cut.bag", dir + "/cut.bag").ok());  // in place
  auto fixed = BagReader::open(dir + "/cut.bag");
  ASSERT_TRUE(fixed.ok());
  EXPECT_TRUE(fixed->info().indexed);
  EXPECT_TRUE(fixed->info().warnings.empty());
  EXPECT_TRUE(readAll(*fixed) == recovered);
  EXPECT_EQ(fixed->connections().size(), damaged->connections().size());
}

TEST(BagDamage, RandomCorruptionNeverCrashes) {
  const auto seed = test::fileBytes(test::realData("rosbag/imu_stationary_serpent.bag"));
  std::mt19937 rng(5);
  for (int i = 0; i < 300; ++i) {
    auto b = seed;
    const int flips = 1 + static_cast<int>(rng() % 40);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
    if (rng() % 3 == 0) b.resize(rng() % b.size());
    auto r = BagReader::openMemory(b, "fuzz.bag");
    if (r.ok()) {
      (void)readAll(*r);
      (void)formatBagInfo(r->info());
    } else {
      EXPECT_FALSE(r.error().message.empty());
    }
  }
}

}  // namespace
}  // namespace traverse
