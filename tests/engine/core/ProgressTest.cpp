#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "core/Progress.hpp"

namespace traverse {
namespace {

TEST(Progress, ChildMapsItsRangeIntoTheParent) {
  std::vector<double> seen;
  Progress p([&](double f, const std::string&) { seen.push_back(f); });
  const Progress second = p.child(0.5, 1.0);
  const Progress quarter = second.child(0.0, 0.5);
  quarter.report(1.0);
  second.report(0.5);
  p.report(2.0);  // clamped
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_DOUBLE_EQ(seen[0], 0.75);
  EXPECT_DOUBLE_EQ(seen[1], 0.75);
  EXPECT_DOUBLE_EQ(seen[2], 1.0);
}

TEST(Progress, CancelIsSharedWithChildrenAcrossThreads) {
  Progress p;
  const Progress c = p.child(0.2, 0.4);
  EXPECT_FALSE(c.cancelled());
  std::thread([&] { p.cancel(); }).join();
  EXPECT_TRUE(c.cancelled());
  EXPECT_TRUE(p.cancelled());
}

TEST(Progress, WarningsReachTheSink) {
  std::vector<std::string> warnings;
  Progress p({}, [&](const std::string& m) { warnings.push_back(m); });
  p.child(0, 0.1).warn("index missing");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "index missing");
  Progress::none().report(0.5);  // a sink-less progress is a no-op
}

}  // namespace
}  // namespace traverse
