// The `traverse` command line, run in-process as a user would call it.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

#include "CliRun.hpp"
#include "SimSessions.hpp"
#include "TestData.hpp"
#include "cli/Cli.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

using test::CliRun;
using test::traverseCli;

std::string shell(const std::string& cmd) { return traverse::test::commandOutput(cmd); }

// "/topic   123 msgs : type" lines of a rosbag-info text, as topic -> count.
std::map<std::string, long> topicCounts(const std::string& info) {
  std::map<std::string, long> counts;
  const std::regex line(R"((/\S+)\s+(\d+) msgs?\b)");
  for (std::sregex_iterator it(info.begin(), info.end(), line), end; it != end; ++it) {
    counts[(*it)[1]] += std::stol((*it)[2]);
  }
  return counts;
}

TEST(Cli, HelpListsEveryCommandAndEachCommandHasHelp) {
  const CliRun r = traverseCli({"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* cmd : {"info", "bag", "convert", "index", "record", "emulate"}) {
    EXPECT_NE(r.out.find(std::string("  ") + cmd), std::string::npos) << cmd;
    const CliRun h = traverseCli({cmd, "--help"});
    EXPECT_EQ(h.code, 0);
    EXPECT_EQ(h.out.rfind("Usage: traverse ", 0), 0u) << h.out;
  }
}

TEST(Cli, UsageErrorsExitWithTwoAndOneLine) {
  CliRun r = traverseCli({"frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = traverseCli({"convert", "--no-such-flag", "a.ply", "b.ply"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--no-such-flag"), std::string::npos);
  r = traverseCli({"info"});
  EXPECT_EQ(r.code, 2);
}

// record and emulate refuse what they cannot do in one line: no device, a malformed
// endpoint, a destination off the loopback interface (emulators never leave 127.0.0.1).
TEST(Cli, RecordAndEmulateRefuseBadTargets) {
  CliRun r = traverseCli({"record", "--out", "/tmp/never.bag"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("traverse record: give at least one device"), std::string::npos) << r.err;
  r = traverseCli({"record", "--out", "/tmp/never.bag", "--vlp16", "localhost:x"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const std::string pcap = test::realData("velodyne/vlp16_gps_mrpt.pcap");
  r = traverseCli({"emulate", "vlp16", "--from", pcap, "--host", "192.168.1.201"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("127.0.0.1 only"), std::string::npos) << r.err;
  r = traverseCli({"emulate", "hokuyo", "--from", pcap, "--host", "10.0.0.7"});
  EXPECT_EQ(r.code, 2);
  r = traverseCli({"emulate", "rplidar"});
  EXPECT_EQ(r.code, 2);
  r = traverseCli({"emulate", "rplidar", "--from", pcap, "--health", "poor"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--health is good, warning or error"), std::string::npos) << r.err;
  r = traverseCli({"record", "--out", "/tmp/never.bag", "--rplidar", "/dev/null", "--rplidar-mode", "fast"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = traverseCli({"emulate", "vlp16", "--from", "/nonexistent.pcap"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, InfoOnAMissingOrForeignFileFailsWithOneSentence) {
  CliRun r = traverseCli({"info", "/nonexistent/recording.bag"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  const std::string junk = test::scratchDir() + "/notes.bin";
  std::ofstream(junk) << "\x01\x02 this is not a survey";
  r = traverseCli({"info", junk});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is not a bag, pcap or point-cloud file"), std::string::npos) << r.err;
}

// An explicit rig file is the user's word: a missing one fails the run (exit 1) in one
// sentence, before the recording is read and before anything is written.
TEST(Cli, SlamWithAMissingRigFileFailsWithOneSentence) {
  const std::string dir = test::scratchDir();
  const std::string rig = dir + "/missing.json";
  const CliRun r = traverseCli({"slam", test::realData("rosbag/psenscan_laserscan_pilz.bag"),
                                "--profile", "rover-2d", "--rig", rig, "--out", dir + "/out"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err, "traverse slam: rig file " + rig + " does not exist\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
  const CliRun help = traverseCli({"slam", "--help"});
  EXPECT_NE(help.out.find("--rig FILE"), std::string::npos) << help.out;
}

// traverse filter --reflections on a cloud without the pose of each point, and wrong flags.
TEST(Cli, FilterReflectionsNeedsPosesAndSaysSo) {
  const std::string dir = test::scratchDir();
  const std::string las = test::realData("pointcloud/las/simple.las");
  CliRun r = traverseCli({"filter", las, "--out", dir + "/out.ply", "--reflections"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("has no pose_id field"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = traverseCli({"filter", las, "--reflections"});
  EXPECT_EQ(r.code, 2);
  r = traverseCli({"filter", las, "--out", dir + "/out.ply"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--reflections"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.ply"));
}

// Filter steps on a real VLP-16 capture run in the order given, each reporting its count.
TEST(Cli, FilterStepsRunInTheOrderGiven) {
  const std::string dir = test::scratchDir();
  const std::string ply = dir + "/sweeps.ply";
  CliRun r = traverseCli({"convert", test::realData("velodyne/vlp16_gps_mrpt.pcap"), ply});
  ASSERT_EQ(r.code, 0) << r.err;
  r = traverseCli({"filter", ply, "--out", dir + "/a.ply", "--range", "0.5,20", "--voxel", "0.1",
                   "--random", "500"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto range = r.out.find("range 0.5-20 m: kept ");
  const auto voxel = r.out.find("voxel 0.1 m (centroid): kept ");
  const auto random = r.out.find("random 500 points: kept 500 of ");
  ASSERT_NE(range, std::string::npos) << r.out;
  ASSERT_NE(voxel, std::string::npos) << r.out;
  ASSERT_NE(random, std::string::npos) << r.out;
  EXPECT_LT(range, voxel);
  EXPECT_LT(voxel, random);
  auto a = readCloudFile(dir + "/a.ply");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->size(), 500u);
  // The other order: voxels of 500 random points are fewer than 500.
  r = traverseCli({"filter", ply, "--out", dir + "/b.ply", "--random", "500", "--voxel", "0.1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(r.out.find("random 500 points"), r.out.find("voxel 0.1 m"));
  auto b = readCloudFile(dir + "/b.ply");
  ASSERT_TRUE(b.ok());
  EXPECT_LT(b->size(), 500u);
  EXPECT_GT(b->size(), 100u);
  // Absurd settings: a one-line usage error, nothing written.
  for (const auto& bad :
       std::vector<std::vector<std::string>>{{"--sor", "0,1"}, {"--radius", "-1,3"}, {"--voxel", "fine"},
        {"--box", "1,2,3"}, {"--mls", "0.1,cubic"}, {"--voxel", "0.1", "--reflections"}}) {
    std::vector<std::string> argv = {"filter", ply, "--out", dir + "/c.ply"};
    argv.insert(argv.end(), bad.begin(), bad.end());
    r = traverseCli(argv);
    EXPECT_EQ(r.code, 2) << bad[0] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/c.ply"));
  }
}

// traverse normals on a real VLP-16 capture: every point gets a unit normal, read back from
// the PLY it writes; a voxel of 0 is a usage error.
TEST(Cli, NormalsWritesAUnitNormalPerPoint) {
  const std::string dir = test::scratchDir();
  const std::string ply = dir + "/sweeps.ply";
  CliRun r = traverseCli({"convert", test::realData("velodyne/vlp16_gps_mrpt.pcap"), ply});
  ASSERT_EQ(r.code, 0) << r.err;
  r = traverseCli({"normals", ply, "--out", dir + "/n.ply"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("oriented away from the centre"), std::string::npos) << r.out;
  auto n = readCloudFile(dir + "/n.ply");
  ASSERT_TRUE(n.ok()) << n.error().message;
  ASSERT_TRUE(n->has(kNormal));
  std::size_t unit = 0;
  for (const auto& v : n->normal) unit += std::abs(v.norm() - 1.0f) < 1e-4f;
  EXPECT_GT(unit, n->size() * 99 / 100);
  r = traverseCli({"normals", ply, "--out", dir + "/m.ply", "--voxel", "0"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.ply"));
}

// The same filter on a SLAM result of the glass hall kept raw (--keep-reflections): the
// mirror images behind the glass walls move to a file of their own, nothing is lost.
TEST(Cli, FilterReflectionsMovesTheMirrorImagesOfAGlassHall) {
  const std::string dir = test::scratchDir();
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.duration = 12.0;
  s.seed = 2;
  s.writeReference = false;
  s.cameras.enabled = false;
  const std::string session = test::simulatedSession("hall-glass", s);
  CliRun r = traverseCli({"slam", session + "/recording.bag", "--out", dir + "/result",
                          "--keep-reflections"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/result/reflections.ply"));
  auto raw = readCloudFile(dir + "/result/cloud.ply");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  r = traverseCli({"filter", dir + "/result/cloud.ply", "--out", dir + "/clean.ply",
                   "--reflections"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::cout << r.out;
  auto kept = readCloudFile(dir + "/clean.ply");
  auto moved = readCloudFile(dir + "/clean_reflections.ply");
  ASSERT_TRUE(kept.ok() && moved.ok());
  EXPECT_EQ(kept->size() + moved->size(), raw->size());
  EXPECT_TRUE(moved->has(kPoseId));
  // The glass walls' ghosts are a sixth of the raw cloud or more on this walk (measured
  // 21 %); the filter keeps at least three quarters of the points.
  EXPECT_GT(moved->size(), raw->size() / 10);
  EXPECT_GT(kept->size(), raw->size() * 3 / 4);
  EXPECT_NE(r.out.find("glass panes"), std::string::npos) << r.out;
}

TEST(Cli, InfoOnRealBagsCountsLikePythonRosbag) {
  for (const char* name : {"turtlesim_uncompressed_rosbagjs.bag", "turtlesim_lz4_rosbagjs.bag",
                           "psenscan_laserscan_pilz.bag", "imu_stationary_serpent.bag"}) {
    const std::string path = test::realData(std::string("rosbag/") + name);
    const CliRun r = traverseCli({"info", path});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string theirs =
        shell("TZ=UTC /usr/bin/python3 -c 'import rosbag,sys; print(rosbag.Bag(sys.argv[1]))' " +
              path + " 2>/dev/null");
    ASSERT_FALSE(theirs.empty()) << "python3-rosbag is not installed";
    const auto ours = topicCounts(r.out);
    EXPECT_FALSE(ours.empty()) << r.out;
    EXPECT_EQ(ours, topicCounts(theirs)) << "ours:\n" << r.out << "\nrosbag:\n" << theirs;
    EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(version:\s+2\.0)"))) << r.out;
  }
}

TEST(Cli, InfoOnPcapAndCloudFiles) {
  CliRun r = traverseCli({"info", test::realData("velodyne/vlp16_gps_mrpt.pcap")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("293"), std::string::npos) << r.out;  // data packets
  r = traverseCli({"info", test::realData("pointcloud/las/simple.las")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1,065"), std::string::npos) << r.out;
}

TEST(Cli, ConvertStreamsBetweenFormatsAndKeepsTheCount) {
  const std::string dir = test::scratchDir();
  CliRun r = traverseCli({"convert", test::realData("pointcloud/las/vegetation_1_3.las"),
                       dir + "/veg.ply"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 10683 points"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PLY binary"), std::string::npos) << r.out;
  r = traverseCli({"convert", dir + "/veg.ply", dir + "/veg.pcd", "--ascii"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = traverseCli({"info", dir + "/veg.pcd"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("10,683"), std::string::npos) << r.out;
  r = traverseCli({"convert", test::realData("pointcloud/las/simple.laz"), dir + "/x.ply"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("LAZ"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.ply"));
}

// traverse index builds an EPT octree; traverse info describes the folder (or its ept.json).
TEST(Cli, IndexBuildsAnEptThatInfoDescribes) {
  const std::string dir = test::scratchDir();
  const std::string las = test::realData("pointcloud/las/vegetation_1_3.las");
  CliRun r = traverseCli({"index", las, "--out", dir + "/veg", "--memory", "512", "--span", "64"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("indexed 10683 points into"), std::string::npos) << r.out;
  for (const std::string& what : {dir + "/veg", dir + "/veg/ept.json"}) {
    r = traverseCli({"info", what});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("Entwine Point Tile 1.0.0 (binary tiles, json hierarchy)"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("points:     10,683"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("span 64"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("GpsTime double"), std::string::npos) << r.out;
  }
  r = traverseCli({"index", las, "--out", dir + "/veg"});  // not an empty folder
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = traverseCli({"index", las});
  EXPECT_EQ(r.code, 2);
  r = traverseCli({"index", las, "--out", dir + "/x", "--memory", "100"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "traverse index: the memory budget must be at least 256 MB\n");
  r = traverseCli({"index", test::realData("pointcloud/las/simple.laz"), "--out", dir + "/laz"});
  EXPECT_EQ(r.code, 1);
  EXPECT_FALSE(std::filesystem::exists(dir + "/laz"));
  std::ofstream(dir + "/veg/ept.json") << "{";
  r = traverseCli({"info", dir + "/veg"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "traverse info: ept.json is not valid JSON\n");
}

TEST(Cli, ReindexRepairsATruncatedRecording) {
  const std::string dir = test::scratchDir();
  const std::string src = test::realData("rosbag/psenscan_laserscan_pilz.bag");
  const auto size = std::filesystem::file_size(src);
  {  // the recorder was killed: the tail (index and part of the last chunk) is gone
    std::ifstream in(src, std::ios::binary);
    std::vector<char> bytes(size * 3 / 4);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(dir + "/cut.bag", std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  CliRun r = traverseCli({"info", dir + "/cut.bag"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  r = traverseCli({"bag", "reindex", dir + "/cut.bag", "--out", dir + "/fixed.bag"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string theirs =
      shell("TZ=UTC /usr/bin/python3 -c 'import rosbag,sys; print(rosbag.Bag(sys.argv[1]))' " +
            dir + "/fixed.bag 2>&1");
  const auto counts = topicCounts(theirs);
  ASSERT_TRUE(counts.count("/laser_scanner/scan")) << theirs;
  EXPECT_GT(counts.at("/laser_scanner/scan"), 300);
  EXPECT_LT(counts.at("/laser_scanner/scan"), 522);
}

}  // namespace
}  // namespace traverse

namespace traverse {
namespace {

TEST(Cli, InfoOnRosbag2McapFoldersAndCutMcapFiles) {
  CliRun r = traverseCli({"info", test::realData("rosbag2_mcap/talker")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Storage id:        mcap"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Topic: /rosout | Type: rcl_interfaces/msg/Log | Count: 10"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Messages:          20"), std::string::npos) << r.out;
  // The same file cut at 2,000 bytes, inside its one chunk (bytes 45-3,010): the chunk and
  // everything after it are lost, the file is scanned and says where it was cut.
  const std::string dir = test::scratchDir();
  std::ifstream in(test::realData("rosbag2_mcap/talker/talker.mcap"), std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::ofstream(dir + "/cut.mcap", std::ios::binary) << bytes.substr(0, 2000);
  r = traverseCli({"info", dir + "/cut.mcap"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Index:             none usable: the file was scanned"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("cut.mcap is cut off at byte 45 of 2000 (no summary)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Messages:          0"), std::string::npos) << r.out;
}

TEST(Cli, SimulateWritesMcapAndRosbag2ThatInfoAndSlamRead) {
  const std::string dir = test::scratchDir();
  CliRun bad = traverseCli({"simulate", "corridor-55m", "--out", dir + "/x", "--format", "db"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--format takes bag, rosbag2, mcap or pcap"), std::string::npos) << bad.err;
  for (const std::string format : {"mcap", "rosbag2"}) {
    const std::string out = dir + "/" + format;
    CliRun r = traverseCli({"simulate", "corridor-55m", "--out", out, "--duration", "6",
                            "--no-cameras", "--no-reference", "--format", format});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out + "/recording.bag"));
    const std::string recording =
        out + (format == "mcap" ? "/recording.mcap" : "/recording_rosbag2");
    ASSERT_TRUE(std::filesystem::exists(recording)) << r.out;
    r = traverseCli({"info", recording});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("Type: sensor_msgs/msg/PointCloud2"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Type: sensor_msgs/msg/Imu"), std::string::npos) << r.out;
    r = traverseCli({"slam", recording, "--out", out + "/result", "--keep-reflections"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream report(out + "/result/report.json");
    std::string text{std::istreambuf_iterator<char>(report), std::istreambuf_iterator<char>()};
    EXPECT_NE(text.find(format == "mcap" ? "\"recordingKind\": \"MCAP file\""
                                         : "\"recordingKind\": \"ROS 2 bag (sqlite3)\""),
              std::string::npos) << text.substr(0, 400);
  }
}

}  // namespace
}  // namespace traverse
