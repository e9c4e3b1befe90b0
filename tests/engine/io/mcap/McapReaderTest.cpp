// McapReader on the real rosbag2-written MCAP files (../shared/data/real/rosbag2_mcap) and on
// files McapWriter writes: every compression, the summary and message indexes, a file cut off
// in its last chunk (scanned up to the cut with a warning), a damaged chunk, bad input.
#include "io/mcap/McapReader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "TestData.hpp"
#include "io/mcap/McapWriter.hpp"
#include "io/rosbag2/CdrReader.hpp"

namespace traverse::mcap {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

const McapChannel* channelOf(const McapSummary& s, const std::string& topic) {
  for (const auto& c : s.channels) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

struct Collected {
  std::vector<std::string> topics;
  std::vector<std::uint64_t> times;
  std::vector<std::vector<std::uint8_t>> data;
};

Collected readAll(const McapReader& r, const std::set<std::string>& topics = {},
                  const Progress& progress = Progress::none()) {
  Collected c;
  auto st = r.forEachMessage(topics, [&](const McapMessageView& m) -> Status {
    c.topics.push_back(m.channel->topic);
    c.times.push_back(m.logTimeNs);
    c.data.emplace_back(m.data, m.data + m.size);
    return {};
  }, progress);
  EXPECT_TRUE(st.ok()) << st.error().message;
  return c;
}

// std_msgs/msg/String in CDR: the string.
std::string cdrString(const std::vector<std::uint8_t>& d) {
  rosbag2::CdrReader r(d.data(), d.size(), "String");
  auto s = r.string();
  return r.failed() ? "<bad>" : s;
}

TEST(McapReader, ReadsRosbag2sTalkerThroughItsSummary) {
  auto r = McapReader::open(test::realData("rosbag2_mcap/talker/talker.mcap"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto& s = r->summary();
  EXPECT_TRUE(s.indexed);
  EXPECT_FALSE(s.truncated);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.profile, "ros2");
  EXPECT_EQ(s.chunkCount, 1u);
  EXPECT_EQ(s.compressions, std::set<std::string>{"zstd"});
  EXPECT_EQ(s.messageCount, 20u);
  ASSERT_NE(channelOf(s, "/topic"), nullptr);
  ASSERT_NE(channelOf(s, "/rosout"), nullptr);
  ASSERT_NE(channelOf(s, "/parameter_events"), nullptr);
  EXPECT_EQ(channelOf(s, "/topic")->messageCount, 10u);
  EXPECT_EQ(channelOf(s, "/rosout")->messageCount, 10u);
  EXPECT_EQ(channelOf(s, "/parameter_events")->messageCount, 0u);
  EXPECT_EQ(channelOf(s, "/topic")->messageEncoding, "cdr");
  const auto* schema = s.schema(channelOf(s, "/topic")->schemaId);
  ASSERT_NE(schema, nullptr);
  EXPECT_EQ(schema->name, "std_msgs/msg/String");
  EXPECT_EQ(schema->encoding, "ros2msg");
  EXPECT_NE(schema->data.find("string data"), std::string::npos);
  // 4.53 s as metadata.yaml says.
  EXPECT_NEAR(static_cast<double>(s.endNs - s.startNs) * 1e-9, 4.53, 0.01);

  const auto topic = readAll(*r, {"/topic"});
  ASSERT_EQ(topic.data.size(), 10u);
  for (std::size_t i = 0; i < topic.data.size(); ++i) {
    EXPECT_EQ(cdrString(topic.data[i]).rfind("Hello, world! ", 0), 0u) << cdrString(topic.data[i]);
    if (i > 0) {
      EXPECT_GE(topic.times[i], topic.times[i - 1]);
    }
  }
  EXPECT_EQ(readAll(*r).data.size(), 20u);
  EXPECT_EQ(readAll(*r, {"/nothing"}).data.size(), 0u);
}

TEST(McapReader, ScanGivesWhatTheSummarySays) {
  // The same file without its summary (cut at the DataEnd record's end): the scan finds the
  // same channels, counts and messages.
  auto bytes = fileBytes(test::realData("rosbag2_mcap/talker/talker.mcap"));
  auto indexed = McapReader::openMemory(bytes, "talker.mcap");
  ASSERT_TRUE(indexed.ok());
  std::vector<std::string> warnings;
  Progress progress({}, [&](const std::string& w) { warnings.push_back(w); });
  bytes.resize(bytes.size() - 200);
  auto scanned = McapReader::openMemory(bytes, "talker-cut.mcap", progress);
  ASSERT_TRUE(scanned.ok()) << scanned.error().message;
  EXPECT_FALSE(scanned->summary().indexed);
  EXPECT_EQ(scanned->summary().messageCount, 20u);
  EXPECT_EQ(channelOf(scanned->summary(), "/topic")->messageCount, 10u);
  EXPECT_EQ(readAll(*scanned).data, readAll(*indexed).data);
}

TEST(McapReader, ReadsTheThreeSplitFilesInOrder) {
  std::uint64_t last = 0, total = 0;
  for (int i = 0; i < 3; ++i) {
    auto r = McapReader::open(test::realData("rosbag2_mcap/split_no_metadata/multiple_files_" +
                                             std::to_string(i) + ".mcap"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    const auto* chatter = channelOf(r->summary(), "/chatter");
    ASSERT_NE(chatter, nullptr);
    EXPECT_GT(chatter->messageCount, 0u);
    const auto all = readAll(*r, {"/chatter"});
    EXPECT_EQ(all.data.size(), chatter->messageCount);
    for (auto t : all.times) {
      EXPECT_GE(t, last);
      last = t;
    }
    total += all.data.size();
  }
  EXPECT_GT(total, 0u);
}

// Writes `n` messages on two channels, chunks of ~`chunk` bytes.
std::string writeSample(const std::string& path, const std::string& compression, int n,
                        std::size_t chunk = 4096) {
  McapWriterSettings ws;
  ws.compression = compression;
  ws.chunkBytes = chunk;
  auto w = McapWriter::open(path, ws);
  EXPECT_TRUE(w.ok());
  auto schema = w->addSchema("std_msgs/msg/String", "ros2msg", "string data\n");
  auto a = w->addChannel("/a", *schema);
  auto b = w->addChannel("/b", *schema);
  for (int i = 0; i < n; ++i) {
    std::vector<std::uint8_t> payload(100 + i % 50, static_cast<std::uint8_t>(i));
    const std::uint64_t t = 1'000'000'000ull + static_cast<std::uint64_t>(i) * 1000;
    EXPECT_TRUE(w->write(i % 3 == 0 ? *b : *a, t, t, payload.data(), payload.size()).ok());
  }
  EXPECT_TRUE(w->close().ok());
  return path;
}

TEST(McapReader, ReadsWhatMcapWriterWritesInEveryCompression) {
  const auto dir = test::scratchDir();
  for (const std::string c : {"none", "lz4", "zstd"}) {
    auto r = McapReader::open(writeSample(dir + "/" + c + ".mcap", c, 500));
    ASSERT_TRUE(r.ok()) << c << ": " << r.error().message;
    const auto& s = r->summary();
    EXPECT_TRUE(s.indexed) << c;
    EXPECT_EQ(s.messageCount, 500u);
    EXPECT_GT(s.chunkCount, 10u);
    EXPECT_EQ(s.compressions, std::set<std::string>{c == "none" ? "" : c});
    EXPECT_EQ(channelOf(s, "/b")->messageCount, 167u);
    const auto all = readAll(*r);
    ASSERT_EQ(all.data.size(), 500u);
    for (int i = 0; i < 500; ++i) {
      EXPECT_EQ(all.times[i], 1'000'000'000ull + static_cast<std::uint64_t>(i) * 1000);
      EXPECT_EQ(all.data[i].size(), 100u + i % 50);
      EXPECT_EQ(all.topics[i], i % 3 == 0 ? "/b" : "/a");
    }
    const auto b = readAll(*r, {"/b"});  // through the message indexes
    EXPECT_EQ(b.data.size(), 167u);
    EXPECT_FALSE(fs::exists(dir + "/" + c + ".mcap.tmp"));
  }
}

TEST(McapReader, ReadsACutFileUpToTheCutWithAWarning) {
  const auto dir = test::scratchDir();
  const auto path = writeSample(dir + "/whole.mcap", "zstd", 500);
  auto whole = McapReader::open(path);
  ASSERT_TRUE(whole.ok());
  const auto all = readAll(*whole);
  auto bytes = fileBytes(path);
  // Cut inside the last chunk: find its offset from the last message index's chunk.
  // The summary and the final chunk's message indexes are lost; the cut is 40 bytes into
  // the last chunk record.
  std::size_t lastChunk = 0;
  for (std::size_t at = 8; at + 9 <= bytes.size();) {
    const std::uint8_t op = bytes[at];
    std::uint64_t len = 0;
    for (int k = 7; k >= 0; --k) len = len << 8 | bytes[at + 1 + static_cast<std::size_t>(k)];
    if (op == 0x06) lastChunk = at;
    if (op == 0x0F) break;
    at += 9 + len;
  }
  ASSERT_GT(lastChunk, 8u);
  bytes.resize(lastChunk + 40);
  std::vector<std::string> warnings;
  Progress progress({}, [&](const std::string& w) { warnings.push_back(w); });
  auto cut = McapReader::openMemory(bytes, "cut.mcap", progress);
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  EXPECT_FALSE(cut->summary().indexed);
  EXPECT_TRUE(cut->summary().truncated);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("cut.mcap is cut off at byte " + std::to_string(lastChunk)),
            std::string::npos) << warnings[0];
  const auto got = readAll(*cut);
  EXPECT_LT(got.data.size(), all.data.size());
  EXPECT_GT(got.data.size(), all.data.size() - 60);  // only the last chunk (~30 messages) lost
  EXPECT_EQ(cut->summary().messageCount, got.data.size());
  for (std::size_t i = 0; i < got.data.size(); ++i) EXPECT_EQ(got.data[i], all.data[i]);
}

TEST(McapReader, SkipsAChunkThatFailsItsCrcWithAWarning) {
  const auto dir = test::scratchDir();
  const auto path = writeSample(dir + "/crc.mcap", "none", 100, 1 << 20);  // one chunk
  auto bytes = fileBytes(path);
  // Flip a payload byte inside the (uncompressed) chunk: its CRC no longer matches.
  bytes[400] ^= 0x5A;
  std::vector<std::string> warnings;
  Progress progress({}, [&](const std::string& w) { warnings.push_back(w); });
  auto r = McapReader::openMemory(bytes, "crc.mcap");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto got = readAll(*r, {}, progress);
  EXPECT_TRUE(got.data.empty());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("fails its CRC"), std::string::npos) << warnings[0];
}

TEST(McapReader, RefusesWhatIsNoMcapInOneSentence) {
  auto r = McapReader::openMemory({'#', 'R', 'O', 'S', 'B', 'A', 'G'}, "x.bag");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "x.bag: is not an MCAP file (no MCAP magic)");
  auto missing = McapReader::open("/nonexistent/file.mcap");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
  // Magic only: nothing in it.
  std::vector<std::uint8_t> magic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  auto empty = McapReader::openMemory(magic, "empty.mcap");
  ASSERT_FALSE(empty.ok());
}

}  // namespace
}  // namespace traverse::mcap
