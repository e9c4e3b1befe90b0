// changes.json read back: what changesJson wrote comes back, and other text is refused.
#include <gtest/gtest.h>

#include "changes/ChangesFile.hpp"

namespace traverse::changes {
namespace {

TEST(ChangesFile, ReadsBackWhatChangesJsonWrote) {
  ChangeResult r;
  Change added;
  added.changeClass = ChangeClass::Added;
  added.min = {1, 2, 0};
  added.max = {1.5, 2.5, 0.8};
  added.points = 120;
  added.volume = 0.2;
  Change moved = added;
  moved.changeClass = ChangeClass::Moved;
  moved.fromMin = {4, 2, 0};
  moved.fromMax = {4.5, 2.5, 0.8};
  r.changes = {added, moved};
  r.registration.rmse = 0.0123;
  r.registration.T_a_b.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  r.levelOfDetection = 0.04;
  auto file = readChangesJson(changesJson(r, ChangeSettings{}));
  ASSERT_TRUE(file.ok()) << file.error().message;
  ASSERT_EQ(file->changes.size(), 2u);
  EXPECT_EQ(file->changes[0].changeClass, ChangeClass::Added);
  EXPECT_EQ(file->changes[0].points, 120u);
  EXPECT_EQ(file->changes[0].max, added.max);
  EXPECT_EQ(file->changes[1].changeClass, ChangeClass::Moved);
  EXPECT_EQ(file->changes[1].fromMin, moved.fromMin);
  EXPECT_DOUBLE_EQ(file->registration.rmse, 0.0123);
  EXPECT_DOUBLE_EQ(file->registration.T_a_b(1, 3), 0.2);
  EXPECT_DOUBLE_EQ(file->levelOfDetection, 0.04);
  EXPECT_DOUBLE_EQ(file->voxel, ChangeSettings{}.voxel);
}

TEST(ChangesFile, RefusesOtherText) {
  EXPECT_FALSE(readChangesJson("not json").ok());
  EXPECT_FALSE(readChangesJson("{\"planes\": []}").ok());
  const auto bad = readChangesJson(
      R"({"changes": [{"class": "vanished", "box": {"min": [0,0,0], "max": [1,1,1]}}]})");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("vanished"), std::string::npos);
}

}  // namespace
}  // namespace traverse::changes
