// Issue 12: a VLP-16 port is one program's. A second bind of a held port (a second Traverse,
// VeloView) fails with one sentence instead of sharing it (with SO_REUSEADDR on both sockets
// the kernel let both bind and handed the sensor's datagrams to only one of them).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "TestData.hpp"
#include "devices/Recorder.hpp"
#include "devices/Udp.hpp"

namespace traverse::test {
namespace {

std::string heldSentence(std::uint16_t port) {
  return "port " + std::to_string(port) +
         " on 127.0.0.1 is held by another program (close it, "
         "or choose another port)";
}

TEST(UdpBind, ASecondBindOfAHeldPortIsOneSentence) {
  auto first = devices::UdpReceiver::bind({"127.0.0.1", 0});
  ASSERT_TRUE(first.ok()) << first.error().message;
  const std::uint16_t port = first->port();
  auto second = devices::UdpReceiver::bind({"127.0.0.1", port});
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().message, heldSentence(port));
}

// The port is free again once its holder closed it (what the Acquire workspace does when it
// switches from monitoring to recording on the same port).
TEST(UdpBind, AClosedPortBindsAgain) {
  std::uint16_t port = 0;
  {
    auto first = devices::UdpReceiver::bind({"127.0.0.1", 0});
    ASSERT_TRUE(first.ok()) << first.error().message;
    port = first->port();
  }
  auto again = devices::UdpReceiver::bind({"127.0.0.1", port});
  EXPECT_TRUE(again.ok()) << again.error().message;
}

// Two recorders of one VLP-16: the second does not open, and says why.
TEST(UdpBind, ASecondRecorderOnAHeldVlp16PortDoesNotOpen) {
  devices::RecorderSettings s;
  s.monitorOnly = true;
  s.vlp16 = devices::Endpoint{"127.0.0.1", 0};
  s.vlp16PositionPort = -1;
  auto first = devices::Recorder::open(s);
  ASSERT_TRUE(first.ok()) << first.error().message;
  s.vlp16->port = (*first)->vlp16Port();
  auto second = devices::Recorder::open(s);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().message, heldSentence(s.vlp16->port));
}

// The real binary: a second `traverse record` on a port the first holds exits 1 with the
// sentence, and writes no bag.
TEST(UdpBind, ASecondTraverseRecordExitsWithTheSentence) {
  auto held = devices::UdpReceiver::bind({"127.0.0.1", 0});
  ASSERT_TRUE(held.ok()) << held.error().message;
  const std::string dir = scratchDir();
  const std::string bag = dir + "/second.bag";
  std::string out;
  const int rc = runCommand(std::string(TRAVERSE_EXE) + " record --out " + bag +
                                " --vlp16 127.0.0.1:" + std::to_string(held->port()) +
                                " --vlp16-position-port -1 --duration 1 2>&1",
                            &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find(heldSentence(held->port())), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;  // one line
  EXPECT_FALSE(std::filesystem::exists(bag));
}

}  // namespace
}  // namespace traverse::test
