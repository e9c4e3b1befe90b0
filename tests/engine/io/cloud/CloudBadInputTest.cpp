// Damaged files: truncated at many offsets, corrupted header fields. Every case must give one
// clear sentence naming the file, never crash, and never report success with wrong data.
#include <gtest/gtest.h>

#include "CloudTestUtil.hpp"
#include "TestData.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse {
namespace {

std::string realCloud(const char* rel) { return test::realData(std::string("pointcloud/") + rel); }

// Files of every format and encoding: the real ones plus ones we write.
std::vector<std::string> sampleFiles(const std::string& dir) {
  std::vector<std::string> files = {realCloud("las/simple.las"), realCloud("las/test1_4.las"),
                                    realCloud("las/vegetation_1_3.las"),
                                    realCloud("pcd/bun0_ascii.pcd"),
                                    realCloud("pcd/office1_kinect_binary_compressed.pcd")};
  const PointCloud room = test::makeRoomCloud(3000, Eigen::Vector3d::Zero());
  for (bool binary : {true, false}) {
    for (const char* ext : {".ply", ".pcd"}) {
      const std::string p = dir + "/room" + (binary ? "_bin" : "_ascii") + ext;
      CloudWriteOptions o;
      o.binary = binary;
      EXPECT_TRUE(writeCloudFile(p, room, o).ok());
      files.push_back(p);
    }
  }
  return files;
}

TEST(Truncated, EveryCutGivesAClearErrorNamingTheFile) {
  const std::string dir = test::scratchDir();
  for (const std::string& path : sampleFiles(dir)) {
    const auto bytes = test::readBytes(path);
    ASSERT_GT(bytes.size(), 100u);
    auto full = readCloudFile(path);
    ASSERT_TRUE(full.ok()) << full.error().message;
    const std::string name = path.substr(path.find_last_of('/') + 1);
    for (double cut : {0.0, 0.001, 0.01, 0.05, 0.3, 0.5, 0.9, 0.999}) {
      auto n = static_cast<std::size_t>(cut * static_cast<double>(bytes.size()));
      if (cut > 0 && n == 0) n = 1;
      std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + static_cast<long>(n));
      const std::string cutPath = dir + "/" + name;
      test::writeBytes(cutPath, part);
      auto r = readCloudFile(cutPath);
      // Text files cut between lines are valid shorter files; then fewer points come back.
      // A cut in trailing padding (PCL pads compressed PCD bodies) still reads everything.
      if (r.ok()) {
        ASSERT_LE(r->size(), full->size()) << name << " cut at " << n;
        for (std::size_t i = 0; i < r->size(); ++i) {
          ASSERT_EQ(r->positions[i], full->positions[i]) << name << " cut at " << n;
        }
        continue;
      }
      EXPECT_EQ(r.error().message.rfind(name, 0), 0u) << r.error().message;
      EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
      EXPECT_TRUE(r.error().kind == ErrorKind::Format) << r.error().message;
    }
  }
}

TEST(Truncated, BinaryCutSaysTruncated) {
  const std::string dir = test::scratchDir();
  for (const char* rel : {"las/simple.las", "pcd/office1_kinect_binary_compressed.pcd"}) {
    auto bytes = test::readBytes(realCloud(rel));
    bytes.resize(bytes.size() * 2 / 3);
    const std::string r0(rel);
    const std::string p = dir + "/cut" + r0.substr(r0.size() - 4);
    test::writeBytes(p, bytes);
    auto r = readCloudFile(p);
    ASSERT_FALSE(r.ok()) << rel;
    EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
  }
}

void patchAndExpect(const std::string& dir, const std::string& src, std::size_t at,
                    std::vector<std::uint8_t> patch, const std::string& expected) {
  auto bytes = test::readBytes(src);
  std::copy(patch.begin(), patch.end(), bytes.begin() + static_cast<long>(at));
  const std::string p = dir + "/patched" + src.substr(src.size() - 4);
  test::writeBytes(p, bytes);
  auto r = readCloudFile(p);
  ASSERT_FALSE(r.ok()) << "patch at " << at << " of " << src;
  EXPECT_NE(r.error().message.find(expected), std::string::npos) << r.error().message;
}

TEST(CorruptHeader, LasFields) {
  const std::string dir = test::scratchDir();
  const std::string las = realCloud("las/simple.las");
  patchAndExpect(dir, las, 0, {'L', 'A', 'Z', 'F'}, "not a recognised point-cloud file");
  patchAndExpect(dir, las, 104, {12}, "point format 12 is not supported");
  patchAndExpect(dir, las, 105, {10, 0}, "needs records of at least 34 bytes");
  patchAndExpect(dir, las, 107, {0xFF, 0xFF, 0xFF, 0x0F}, "truncated");
  patchAndExpect(dir, las, 96, {0xFF, 0xFF, 0xFF, 0x7F}, "outside the file");
  patchAndExpect(dir, las, 131, {0, 0, 0, 0, 0, 0, 0, 0}, "invalid scale");
  patchAndExpect(dir, las, 94, {100, 0}, "header size 100 is too small");
  patchAndExpect(dir, las, 104, {0x83}, "LAZ-compressed");
}

TEST(CorruptHeader, PcdAndPlyKeywords) {
  const std::string dir = test::scratchDir();
  const std::string bun = realCloud("pcd/bun0_ascii.pcd");
  const auto text = test::readBytes(bun);
  const std::string s(text.begin(), text.end());
  auto replaced = [&](const std::string& from, const std::string& to,
                      const std::string& from2 = {}, const std::string& to2 = {}) {
    std::string t = s;
    t.replace(t.find(from), from.size(), to);
    if (!from2.empty()) t.replace(t.find(from2), from2.size(), to2);
    return std::vector<std::uint8_t>(t.begin(), t.end());
  };
  auto expectError = [&](const std::vector<std::uint8_t>& b, const char* ext, const std::string& want) {
    const std::string p = dir + "/bad" + ext;
    test::writeBytes(p, b);
    auto r = readCloudFile(p);
    ASSERT_FALSE(r.ok()) << want;
    EXPECT_NE(r.error().message.find(want), std::string::npos) << r.error().message;
  };
  expectError(replaced("SIZE 4 4 4 4 4 4 4", "SIZE 4 4 4"), ".pcd", "SIZE or TYPE");
  expectError(replaced("TYPE F F F F F F F", "TYPE F F F F F F Q"), ".pcd", "unsupported TYPE");
  expectError(replaced("WIDTH 397", "WIDTH 398"), ".pcd", "differs from POINTS");
  expectError(replaced("POINTS 397", "POINTS 900", "WIDTH 397", "WIDTH 900"), ".pcd", "ends after 397 of 900 points");
  expectError(replaced("DATA ascii", "DATA zip"), ".pcd", "unknown PCD DATA kind");
  expectError(replaced("0.11349 ", "0.1x349 "), ".pcd", "is not a number");
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                          "property float y\nproperty float z\nend_header\n1 2 3\n4 5\n";
  expectError({ply.begin(), ply.end()}, ".ply", "ends after 1 of 2 vertices");
  std::string noz = ply;
  noz.replace(noz.find("property float z\n"), 17, "");
  expectError({noz.begin(), noz.end()}, ".ply", "lacks an x, y or z");
  std::string noEnd = ply.substr(0, ply.find("end_header"));
  expectError({noEnd.begin(), noEnd.end()}, ".ply", "no end_header");
  std::string badType = ply;
  badType.replace(badType.find("float y"), 7, "quad y");
  expectError({badType.begin(), badType.end()}, ".ply", "unknown type (header line 5)");
}

TEST(CorruptBody, LzfStreamCorruption) {
  const std::string dir = test::scratchDir();
  auto bytes = test::readBytes(realCloud("pcd/office1_kinect_binary_compressed.pcd"));
  // Overwrite a stretch in the middle of the compressed body with back-references that
  // point before the start of the output.
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] = 0xFF;
  const std::string p = dir + "/lzf.pcd";
  test::writeBytes(p, bytes);
  auto r = readCloudFile(p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("LZF-compressed body is corrupt"), std::string::npos)
      << r.error().message;
}

TEST(BadInput, MissingEmptyAndForeignFiles) {
  const std::string dir = test::scratchDir();
  auto missing = readCloudFile(dir + "/nope.ply");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
  test::writeBytes(dir + "/empty.ply", {});
  auto empty = readCloudFile(dir + "/empty.ply");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("is empty"), std::string::npos);
  auto image = readCloudFile(test::realData("images/stereo_mrpt/0_left.jpg"));
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.error().message.find("not a recognised point-cloud file"), std::string::npos);
  auto folder = readCloudFile(dir);
  ASSERT_FALSE(folder.ok());
  EXPECT_EQ(folder.error().kind, ErrorKind::Io);
  auto unknown = writeCloudFile(dir + "/x.obj", test::makeRoomCloud(10, {0, 0, 0}));
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("unknown point-cloud extension"), std::string::npos);
}

}  // namespace
}  // namespace traverse
