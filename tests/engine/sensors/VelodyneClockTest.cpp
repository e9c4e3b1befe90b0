// The VLP-16's µs-past-the-hour clock on the host's (sensors/VelodyneClock.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sensors/VelodyneClock.hpp"

namespace traverse::sensors {
namespace {

constexpr std::uint32_t kHourUs = 3600u * 1000000u;

// Packets every 1327 µs across the top of the hour, arriving 50-3000 µs late at random
// (with a 100 ms late burst): once settled, every stamp is its firing time plus one
// constant, the least delay of the first second, whatever the arrival jitter.
TEST(VelodyneClock, UnwrapsTheHourAndKeepsTheJitterOut) {
  VelodyneClock clock;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> delay(50e-6, 3000e-6);
  const double host0 = 1.7e9;
  const std::uint32_t device0 = kHourUs - 2000000;  // 2 s before the hour
  double constant = 0, spread = 0, previous = -1;
  bool first = true;
  for (int k = 0; k < 8000; ++k) {  // 10.6 s
    const std::uint64_t firing = static_cast<std::uint64_t>(device0) + 1327ull * k;
    const double trueHost = host0 + 1327e-6 * k;
    const double late = (k >= 3000 && k < 3075) ? 0.1 : delay(random);
    const double t = clock.stamp(static_cast<std::uint32_t>(firing % kHourUs), trueHost + late);
    ASSERT_GT(t, previous);
    previous = t;
    if (!clock.settled()) continue;
    if (first) constant = t - trueHost;
    first = false;
    spread = std::max(spread, std::abs((t - trueHost) - constant));
  }
  EXPECT_EQ(clock.hourRollovers(), 1u);
  EXPECT_EQ(clock.resyncs(), 0u);
  EXPECT_EQ(clock.slews(), 0u);
  EXPECT_LT(spread, 1e-6);  // double rounding of ~1.7e9 s only
  EXPECT_GE(constant, 50e-6 - 1e-7);  // never before the least delay
  EXPECT_LT(constant, 100e-6);        // 750 draws in the first second find the floor
}

// A sensor clock 40 ppm slow (a crystal's tolerance): the offset slews (100 ppm) after the
// 10 s windows that find it more than 0.5 ms off, never steps, and the stamps stay within
// 0.5 ms + a window's drift (0.4 ms) + a slew's lag of the firing times over ten minutes.
TEST(VelodyneClock, FollowsADriftBySlewing) {
  VelodyneClock clock;
  const double host0 = 5000.0;
  double worst = 0, previous = -1, worstStep = 0;
  for (int k = 0; k < 600 * 754; ++k) {
    const double trueHost = host0 + k / 754.0;
    const auto device = static_cast<std::uint32_t>(std::llround(k / 754.0 * (1 - 40e-6) * 1e6));
    const double t = clock.stamp(device, trueHost + 100e-6);
    if (previous > 0) worstStep = std::max(worstStep, std::abs((t - previous) - 1 / 754.0));
    previous = t;
    if (clock.settled()) worst = std::max(worst, std::abs(t - trueHost));
  }
  EXPECT_GT(clock.slews(), 5u);
  EXPECT_LT(worst, 1.5e-3);
  EXPECT_LT(worstStep, 2e-6);  // 140 ppm of a 1.3 ms spacing, and the µs rounding
}

// A device clock that jumps (a reboot, a GPS lock) restarts the mapping and is counted; a
// late packet from before the rollover steps back, not an hour forward.
TEST(VelodyneClock, ResyncsOnAJumpAndTakesALatePacketAsLate) {
  VelodyneClock clock;
  const double t0 = clock.stamp(kHourUs - 1000, 100.0);
  const double t1 = clock.stamp(500, 100.0015);  // across the hour: 1.5 ms later
  EXPECT_NEAR(t1 - t0, 1.5e-3, 1e-9);
  const double late = clock.stamp(kHourUs - 200, 100.0016);  // from before the rollover
  EXPECT_NEAR(late - t0, 0.8e-3, 1e-9);
  EXPECT_EQ(clock.hourRollovers(), 1u);
  const double jumped = clock.stamp(1234567890u % kHourUs, 100.002);
  EXPECT_EQ(clock.resyncs(), 1u);
  EXPECT_NEAR(jumped, 100.002, 1e-9);  // mapped afresh onto its arrival
}

}  // namespace
}  // namespace traverse::sensors
