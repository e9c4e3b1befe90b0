// The cloud IN of every command that reads one: a SLAM result folder is read as its
// cloud.ply (the same output as the file itself), a folder without one and a cloud without
// points are one-line errors (exit 1), for each command.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "CliRun.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

using test::traverseCli;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// A real VLP-16 sweep (Nebula's ground truth of the dual-return capture) as a SLAM folder's
// cloud.ply.
std::string slamFolder(const std::string& dir) {
  auto cloud = readCloudFile(test::realData("velodyne/nebula_vlp16_dual_groundtruth.pcd"));
  EXPECT_TRUE(cloud.ok()) << cloud.error().message;
  const std::string folder = dir + "/slam";
  std::filesystem::create_directories(folder);
  EXPECT_TRUE(writeCloudFile(folder + "/cloud.ply", *cloud).ok());
  return folder;
}

TEST(InputCloud, ASlamFolderReadsAsItsCloudPly) {
  const std::string dir = test::scratchDir();
  const std::string folder = slamFolder(dir);
  for (const std::string in : {folder, folder + "/cloud.ply"}) {
    const std::string tag = in == folder ? "folder" : "file";
    const auto planes = traverseCli({"planes", in, "--out", dir + "/planes-" + tag + ".json"});
    EXPECT_EQ(planes.code, 0) << planes.err;
    const auto section =
        traverseCli({"section", in, "--z", "0", "--dz", "0.5", "--out", dir + "/" + tag + ".svg"});
    EXPECT_EQ(section.code, 0) << section.err;
  }
  const std::string planes = slurp(dir + "/planes-folder.json");
  EXPECT_GT(planes.size(), 100u);
  EXPECT_EQ(planes, slurp(dir + "/planes-file.json"));
  EXPECT_EQ(slurp(dir + "/folder.svg"), slurp(dir + "/file.svg"));
}

TEST(InputCloud, AFolderWithoutCloudAndAnEmptyCloudAreOneLineErrors) {
  const std::string dir = test::scratchDir();
  std::filesystem::create_directories(dir + "/not-slam");
  ASSERT_TRUE(writeCloudFile(dir + "/empty.ply", PointCloud{}).ok());
  std::ofstream(dir + "/design.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::vector<std::vector<std::string>> commands = {
      {"planes", "IN", "--out", dir + "/p.json"},
      {"labels", "IN", dir + "/l.ply"},
      {"floorplan", "IN", "--out", dir + "/plan.json"},
      {"mesh", "IN", "--out", dir + "/m.obj"},
      {"section", "IN", "--out", dir + "/s.svg"},
      {"filter", "IN", "--out", dir + "/f.ply", "--voxel", "0.05"},
      {"normals", "IN", "--out", dir + "/n.ply"},
      {"asbuilt", "IN", dir + "/design.obj", "--out", dir + "/d.csv"},
      {"compare", "IN", "IN", "--out", dir + "/c.json"},
  };
  for (auto args : commands) {
    for (const std::string& in : {dir + "/not-slam", dir + "/empty.ply"}) {
      std::replace(args.begin(), args.end(), std::string("IN"), in);
      const auto r = traverseCli(args);
      EXPECT_EQ(r.code, 1) << args[0] << " " << in << ": " << r.err;
      EXPECT_EQ(lines(r.err), 1) << args[0] << ": " << r.err;
      const bool folder = in.find("not-slam") != std::string::npos;
      EXPECT_NE(r.err.find(folder ? "without cloud.ply" : "no points"), std::string::npos)
          << args[0] << ": " << r.err;
      std::replace(args.begin(), args.end(), in, std::string("IN"));
    }
  }
}

}  // namespace
}  // namespace traverse
