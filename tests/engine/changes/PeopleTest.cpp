// People walking through must not become changes: hall-glass (four walking people, two glass
// walls) surveyed twice with the backpack (seeds 1 and 2: other walking speeds, so the people
// are met at other places), 40 s each (the people cross the hall in it; the whole path would
// double the test's time), each run through the SLAM; nothing in the building changed.
#include <gtest/gtest.h>

#include <iostream>

#include "EpochSessions.hpp"
#include "changes/Changes.hpp"

namespace traverse::changes {
namespace {

TEST(ChangesPeople, TwoSurveysOfAHallWithWalkingPeopleHaveNoChange) {
  sim::SimulationSettings s;
  s.rig = "backpack-vlp16";
  s.cameras.enabled = false;
  s.writeReference = false;
  s.duration = 40.0;
  s.seed = 1;
  const auto e1 = test::slamSession("hall-glass", s);
  s.seed = 2;
  const auto e2 = test::slamSession("hall-glass", s);
  ASSERT_FALSE(::testing::Test::HasFailure());
  auto a = loadEpoch(e1.slam);
  ASSERT_TRUE(a.ok()) << a.error().message;
  auto b = loadEpoch(e2.slam);
  ASSERT_TRUE(b.ok()) << b.error().message;
  auto r = detectChanges(*a, *b);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::size_t claimed = 0;
  for (const auto& c : r->changes) {
    std::cout << "  " << changeClassName(c.changeClass) << " " << c.min.transpose() << " .. "
              << c.max.transpose() << ", " << c.volume << " m3\n";
    if (c.changeClass != ChangeClass::Unobserved && c.volume > 0.05) ++claimed;
  }
  std::cout << "registration rmse " << r->registration.rmse << " m; changes above 0.05 m3 "
            << "(added, removed, moved): " << claimed << "\n";
  EXPECT_EQ(claimed, 0u);
}

}  // namespace
}  // namespace traverse::changes
