// The recorder's hooks for the window's Acquire workspace (Recorder.hpp): the live taps see
// every message and event the bag gets, a monitor-only run writes nothing yet reports the
// device as a recording does, and Recorder::mark becomes a marker event. On a real VLP-16
// capture replayed over 127.0.0.1.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "Loopback.hpp"
#include "TestData.hpp"

namespace traverse::test {
namespace {

using nlohmann::json;

struct Tapped {
  std::size_t scans = 0;
  std::vector<std::string> events;
};

std::vector<devices::EmulatedDatagram> realCapture() {
  auto source = devices::loadVlp16Recording(realData("velodyne/vlp16_gps_mrpt.pcap"));
  EXPECT_TRUE(source.ok()) << source.error().message;
  return source.ok() ? std::move(*source) : std::vector<devices::EmulatedDatagram>{};
}

std::size_t dataPackets(const std::vector<devices::EmulatedDatagram>& source) {
  return static_cast<std::size_t>(std::count_if(
      source.begin(), source.end(), [](const auto& d) { return !d.position; }));
}

}  // namespace

// Recording: the taps' scans and events are the bag's, one for one (the bag reads in record
// time order, the taps see the write order: events are compared as sets); a marker
// given from the tap (another thread would do the same) is in the bag with its label.
TEST(RecorderTaps, TheTapsSeeWhatTheBagGetsAndAMarkerIsAnEvent) {
  const auto source = realCapture();
  ASSERT_FALSE(source.empty());
  const std::string bag = scratchDir() + "/tapped.bag";
  Tapped tapped;
  devices::Recorder* recorder = nullptr;
  const auto run = recordOverLoopback(
      source, {}, bag, true,
      [&](devices::RecorderSettings& s) {
        s.onMessage = [&](const std::string& topic, double, const std::vector<std::uint8_t>&) {
          if (topic == "/velodyne_packets" && ++tapped.scans == 3) recorder->mark("third scan");
        };
        s.onEvent = [&](const std::string& e) { tapped.events.push_back(e); };
      },
      [&](devices::Recorder& r) { recorder = &r; });
  const auto scans = readScans(bag);
  EXPECT_GE(scans.size(), 3u);
  EXPECT_EQ(tapped.scans, scans.size());
  EXPECT_EQ(tapped.scans, run.recorded.scans);
  auto inBag = readEvents(bag);
  std::sort(inBag.begin(), inBag.end());
  auto seen = tapped.events;
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, inBag);
  EXPECT_EQ(run.recorded.markers, 1u);
  ASSERT_EQ(countEvents(bag, "marker"), 1u);
  for (const auto& e : readEvents(bag)) {
    const json j = json::parse(e);
    if (j["event"] == "marker") {
      EXPECT_EQ(j["label"], "third scan");
      EXPECT_EQ(j["device"], "recorder");
    }
    if (j["event"] == "recording_stopped") {
      EXPECT_EQ(j["markers"], 1);
    }
  }
  std::cout << tapped.scans << " scans and " << tapped.events.size()
            << " events tapped, as many in the bag\n";
}

// Monitoring: every data packet received and counted as a recording counts it, the taps see
// the scans and the connected event, and no file is written.
TEST(RecorderTaps, MonitoringReportsTheDeviceAndWritesNothing) {
  const auto source = realCapture();
  ASSERT_FALSE(source.empty());
  const std::string bag = scratchDir() + "/monitor.bag";
  std::filesystem::remove(bag);
  Tapped tapped;
  const auto run = recordOverLoopback(source, {}, bag, true, [&](devices::RecorderSettings& s) {
    s.monitorOnly = true;
    s.out.clear();
    s.onMessage = [&](const std::string& topic, double, const std::vector<std::uint8_t>&) {
      tapped.scans += topic == "/velodyne_packets";
    };
    s.onEvent = [&](const std::string& e) { tapped.events.push_back(e); };
  });
  EXPECT_FALSE(std::filesystem::exists(bag));
  EXPECT_EQ(run.recorded.dataPackets, dataPackets(source));
  EXPECT_EQ(run.recorded.kernelDrops + run.recorded.queueDrops, 0u);
  EXPECT_GT(tapped.scans, 0u);
  EXPECT_EQ(tapped.scans, run.recorded.scans);
  const auto named = [&](const std::string& name) {
    return std::count_if(tapped.events.begin(), tapped.events.end(),
                         [&](const std::string& e) { return json::parse(e)["event"] == name; });
  };
  EXPECT_EQ(named("connected"), 1);
  EXPECT_EQ(named("recording_stopped"), 1);
}

}  // namespace traverse::test
