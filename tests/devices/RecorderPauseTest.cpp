// Issue 12: pausing a recording (Recorder::pause / resume, the Acquire dock's Pause). The
// simulated corridor walk over 127.0.0.1, paused 2.0 s in for 1.5 s: no scan in the bag was
// received or begun (its first packet's firing) in the paused interval, scans before and after it,
// the `paused` and `resumed` events in /traverse/events with the pause's length, and the totals
// count only what was written.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "Loopback.hpp"
#include "TestData.hpp"

namespace traverse::test {
namespace {

using nlohmann::json;

TEST(RecorderPause, NothingOfThePausedTimeIsWrittenAndThePauseIsInTheEvents) {
  auto source = devices::loadVlp16Recording(corridorPacketSession() + "/recording.bag");
  ASSERT_TRUE(source.ok()) << source.error().message;
  const std::string bag = scratchDir() + "/paused.bag";
  devices::Vlp16EmulatorSettings e;
  e.duration = 6.0;  // [s] of the walk
  std::thread pauser;
  std::atomic<bool> pausedTwice{true}, resumedTwice{true}, pausedOk{false}, resumedOk{false};
  std::atomic<std::size_t> tappedWhilePaused{0};
  std::atomic<bool> inPause{false};
  const auto run = recordOverLoopback(
      *source, e, bag, false,
      [&](devices::RecorderSettings& s) {
        s.onMessage = [&](const std::string& topic, double, const std::vector<std::uint8_t>&) {
          if (topic == "/velodyne_packets" && inPause) ++tappedWhilePaused;
        };
      },
      [&](devices::Recorder& r) {
        pauser = std::thread([&r, &pausedOk, &resumedOk, &pausedTwice, &resumedTwice, &inPause] {
          std::this_thread::sleep_for(std::chrono::milliseconds(2300));  // 2.0 s of packets
          EXPECT_FALSE(r.resume());                                      // not paused
          pausedOk = r.pause();
          inPause = true;
          pausedTwice = r.pause();
          EXPECT_TRUE(r.paused());
          std::this_thread::sleep_for(std::chrono::milliseconds(1500));
          inPause = false;
          resumedOk = r.resume();
          resumedTwice = r.resume();
          EXPECT_FALSE(r.paused());
        });
      });
  pauser.join();
  EXPECT_TRUE(pausedOk);
  EXPECT_TRUE(resumedOk);
  EXPECT_FALSE(pausedTwice);
  EXPECT_FALSE(resumedTwice);

  double pausedAt = 0.0, resumedAt = 0.0, pausedFor = 0.0;
  std::size_t pauseEvents = 0, resumeEvents = 0;
  for (const auto& text : readEvents(bag)) {
    const json j = json::parse(text);
    if (j["event"] == "paused") {
      ++pauseEvents;
      pausedAt = j["t"];
    } else if (j["event"] == "resumed") {
      ++resumeEvents;
      resumedAt = j["t"];
      pausedFor = j["paused_s"];
      EXPECT_FALSE(j.contains("at_stop"));
    } else if (j["event"] == "recording_stopped") {
      EXPECT_EQ(j["paused_messages"].get<std::size_t>(), run.recorded.pausedMessages);
    }
  }
  ASSERT_EQ(pauseEvents, 1u);
  ASSERT_EQ(resumeEvents, 1u);
  EXPECT_NEAR(resumedAt - pausedAt, 1.5, 0.1);  // the sleep's 1.5 s, on a busy machine
  EXPECT_DOUBLE_EQ(pausedFor, resumedAt - pausedAt);
  EXPECT_DOUBLE_EQ(run.recorded.pausedSeconds, pausedFor);

  const auto scans = readScans(bag);
  std::size_t before = 0, after = 0;
  double lastBefore = 0.0, firstAfter = 0.0;
  for (const auto& s : scans) {
    const double stamp = s.scan.packets.front().stamp.toSec();  // its first firing
    EXPECT_FALSE(s.recordTime >= pausedAt && s.recordTime <= resumedAt) << s.recordTime;
    EXPECT_FALSE(stamp >= pausedAt && stamp <= resumedAt) << stamp;
    for (const auto& p : s.scan.packets) {  // no packet of the pause either
      EXPECT_FALSE(p.stamp.toSec() > pausedAt + 0.001 && p.stamp.toSec() < resumedAt)
          << std::fixed << "scan recorded at " << s.recordTime << " stamped " << stamp
          << ": a packet at " << p.stamp.toSec() << ", paused " << pausedAt << " to " << resumedAt;
    }
    if (s.recordTime < pausedAt) {
      ++before;
      lastBefore = s.recordTime;
    } else {
      ++after;
      if (firstAfter == 0.0) firstAfter = s.recordTime;
    }
  }
  std::cout << scans.size() << " scans written: " << before << " before the pause, " << after
            << " after; " << run.recorded.pausedMessages << " kept out (" << tappedWhilePaused
            << " tapped while paused); " << pausedFor << " s paused; the bag's gap "
            << firstAfter - lastBefore << " s\n";
  // 10 revolutions a second: ~20 before (2.0 s of packets) and ~25 after (the last 2.5 s of
  // the 6 s); measured 20 and 26.
  EXPECT_GE(before, 15u);
  EXPECT_GE(after, 20u);
  EXPECT_GE(firstAfter - lastBefore, 1.5);  // the paused time, no less
  EXPECT_EQ(scans.size(), run.recorded.scans);
  EXPECT_GE(run.recorded.pausedMessages, 13u);  // ~15 revolutions in 1.5 s, 2 at the edges
  EXPECT_GT(tappedWhilePaused, 10u);            // the live view went on
}

}  // namespace
}  // namespace traverse::test
