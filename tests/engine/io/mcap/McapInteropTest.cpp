// MCAP interop with npm's @mcap/core (the reference TypeScript implementation; @mcap/support
// for its lz4/zstd decompression, @mcap/nodejs for file access), run under node:
//   - @mcap/core's indexed reader and its stream reader (which checks every CRC and record)
//     read what McapWriter writes, with zstd and lz4 chunks: message counts per topic,
//     schemas and profile as written;
//   - McapReader reads what @mcap/core's McapWriter writes (a small node script writes it).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "NpmReaders.hpp"
#include "TestData.hpp"
#include "io/mcap/McapReader.hpp"
#include "io/mcap/McapWriter.hpp"

namespace traverse::mcap {
namespace {

const std::vector<std::string> kModules = {"@mcap/core", "@mcap/support", "@mcap/nodejs"};

std::string writeScript(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string shell(const std::string& command) {
  std::string out;
  test::runCommand(command, &out);
  return out;
}

// A ROS 2-like file: two typed channels, `n` messages, chunked.
std::string writeTraverseFile(const std::string& path, const std::string& compression, int n) {
  McapWriterSettings s;
  s.compression = compression;
  s.chunkBytes = 8192;
  auto w = McapWriter::open(path, s);
  EXPECT_TRUE(w.ok());
  auto imu = w->addSchema("sensor_msgs/msg/Imu", "ros2msg", "std_msgs/Header header\n");
  auto scan = w->addSchema("velodyne_msgs/msg/VelodyneScan", "ros2msg", "std_msgs/Header header\n");
  auto a = w->addChannel("/imu/data", *imu, "cdr", {{"offered_qos_profiles", ""}});
  auto b = w->addChannel("/velodyne_packets", *scan);
  for (int i = 0; i < n; ++i) {
    std::vector<std::uint8_t> payload(i % 10 == 0 ? 3000 : 300, static_cast<std::uint8_t>(i));
    const std::uint64_t t = 1'700'000'000'000'000'000ull + static_cast<std::uint64_t>(i) * 5'000'000;
    EXPECT_TRUE(w->write(i % 10 == 0 ? *b : *a, t, t, payload.data(), payload.size()).ok());
  }
  EXPECT_TRUE(w->close().ok());
  return path;
}

TEST(McapInterop, McapCoreReadsWhatTraverseWrites) {
  const std::string root = test::npmRootWith(kModules);
  if (root.empty()) GTEST_FAIL() << test::npmReaderMissing("npm's @mcap/core, @mcap/support and @mcap/nodejs");
  const std::string dir = test::scratchDir();
  const std::string script = writeScript(dir, "read.js", R"JS(
const { McapIndexedReader, McapStreamReader } = require('@mcap/core');
const { loadDecompressHandlers } = require('@mcap/support');
const { FileHandleReadable } = require('@mcap/nodejs');
const fs = require('fs');
(async () => {
  const decompressHandlers = await loadDecompressHandlers();
  const handle = await fs.promises.open(process.argv[2], 'r');
  const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle),
                                                      decompressHandlers });
  const counts = {};
  let last = 0n, ordered = true;
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    counts[topic] = (counts[topic] || 0) + 1;
    if (m.logTime < last) ordered = false;
    last = m.logTime;
  }
  const schemas = [...reader.schemasById.values()].map(s => s.name + ':' + s.encoding).sort();
  // The stream reader walks every record and validates the CRCs.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(fs.readFileSync(process.argv[2]));
  let records = 0, streamMessages = 0, rec;
  while ((rec = stream.nextRecord())) { records++; if (rec.type === 'Message') streamMessages++; }
  console.log(JSON.stringify({ profile: reader.header.profile, library: reader.header.library,
    counts, schemas, ordered, chunks: reader.chunkIndexes.length,
    statistics: Number(reader.statistics.messageCount), streamMessages, done: stream.done() }));
  await handle.close();
})().catch(e => { console.log('ERROR ' + e.message); process.exit(1); });
)JS");
  for (const std::string compression : {"zstd", "lz4", "none"}) {
    const auto file = writeTraverseFile(dir + "/traverse_" + compression + ".mcap", compression, 400);
    const std::string out = shell("NODE_PATH='" + root + "' node " + script + " " + file + " 2>&1");
    EXPECT_NE(out.find("\"profile\":\"ros2\""), std::string::npos) << compression << ": " << out;
    EXPECT_NE(out.find("\"library\":\"traverse\""), std::string::npos) << out;
    EXPECT_NE(out.find("\"counts\":{\"/velodyne_packets\":40,\"/imu/data\":360}"),
              std::string::npos) << out;
    EXPECT_NE(out.find("\"schemas\":[\"sensor_msgs/msg/Imu:ros2msg\","
                       "\"velodyne_msgs/msg/VelodyneScan:ros2msg\"]"), std::string::npos) << out;
    EXPECT_NE(out.find("\"ordered\":true"), std::string::npos) << out;
    EXPECT_NE(out.find("\"statistics\":400"), std::string::npos) << out;
    EXPECT_NE(out.find("\"streamMessages\":400,\"done\":true"), std::string::npos) << out;
    EXPECT_EQ(out.find("\"chunks\":0,"), std::string::npos) << out;
  }
}

TEST(McapInterop, TraverseReadsWhatMcapCoreWrites) {
  const std::string root = test::npmRootWith(kModules);
  if (root.empty()) GTEST_FAIL() << test::npmReaderMissing("npm's @mcap/core, @mcap/support and @mcap/nodejs");
  const std::string dir = test::scratchDir();
  const std::string file = dir + "/mcapcore.mcap";
  const std::string script = writeScript(dir, "write.js", R"JS(
const { McapWriter } = require('@mcap/core');
const { FileHandleWritable } = require('@mcap/nodejs');
const fs = require('fs');
(async () => {
  const handle = await fs.promises.open(process.argv[2], 'w');
  const writer = new McapWriter({ writable: new FileHandleWritable(handle), chunkSize: 4096 });
  await writer.start({ profile: 'ros2', library: 'mcap-core-test' });
  const enc = new TextEncoder();
  const s = await writer.registerSchema({ name: 'std_msgs/msg/String', encoding: 'ros2msg',
                                          data: enc.encode('string data\n') });
  const chatter = await writer.registerChannel({ topic: '/chatter', messageEncoding: 'cdr',
                                                 schemaId: s, metadata: new Map() });
  const other = await writer.registerChannel({ topic: '/other', messageEncoding: 'cdr',
                                               schemaId: s, metadata: new Map([['k', 'v']]) });
  for (let i = 0; i < 300; i++) {
    const text = 'message ' + i;
    // CDR std_msgs/String: header 00 01 00 00, uint32 length with the NUL, bytes, NUL.
    const data = new Uint8Array(4 + 4 + text.length + 1);
    data.set([0, 1, 0, 0]);
    new DataView(data.buffer).setUint32(4, text.length + 1, true);
    data.set(enc.encode(text), 8);
    await writer.addMessage({ channelId: i % 4 === 0 ? other : chatter, sequence: i,
                              logTime: 1000000000n + BigInt(i) * 1000n,
                              publishTime: 1000000000n + BigInt(i) * 1000n, data });
  }
  await writer.end();
  await handle.close();
  console.log('written');
})().catch(e => { console.log('ERROR ' + e.message); process.exit(1); });
)JS");
  const std::string out = shell("NODE_PATH='" + root + "' node " + script + " " + file + " 2>&1");
  ASSERT_NE(out.find("written"), std::string::npos) << out;
  auto r = McapReader::open(file);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto& s = r->summary();
  EXPECT_TRUE(s.indexed);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.profile, "ros2");
  EXPECT_EQ(s.library, "mcap-core-test");
  EXPECT_EQ(s.messageCount, 300u);
  EXPECT_GT(s.chunkCount, 1u);
  ASSERT_EQ(s.channels.size(), 2u);
  std::map<std::string, const McapChannel*> byTopic;
  for (const auto& c : s.channels) byTopic[c.topic] = &c;
  ASSERT_TRUE(byTopic.count("/chatter") && byTopic.count("/other"));
  EXPECT_EQ(byTopic["/chatter"]->messageCount, 225u);
  EXPECT_EQ(byTopic["/other"]->messageCount, 75u);
  EXPECT_EQ(byTopic["/other"]->metadata.at("k"), "v");
  ASSERT_NE(s.schema(byTopic["/chatter"]->schemaId), nullptr);
  EXPECT_EQ(s.schema(byTopic["/chatter"]->schemaId)->name, "std_msgs/msg/String");
  int i = 0;
  auto st = r->forEachMessage({}, [&](const McapMessageView& m) -> Status {
    const std::string text = "message " + std::to_string(i);
    EXPECT_EQ(m.channel->topic, i % 4 == 0 ? "/other" : "/chatter");
    EXPECT_EQ(m.logTimeNs, 1000000000ull + static_cast<std::uint64_t>(i) * 1000);
    EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(m.data) + 8, m.size - 9), text);
    ++i;
    return {};
  });
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_EQ(i, 300);
  int others = 0;
  ASSERT_TRUE(r->forEachMessage({"/other"}, [&](const McapMessageView&) -> Status {
                 ++others;
                 return {};
               }).ok());
  EXPECT_EQ(others, 75);
}

}  // namespace
}  // namespace traverse::mcap
