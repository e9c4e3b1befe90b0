// The pan-tilt LiDAR-Lite line protocol (sensors/PanTilt.hpp): hand-written lines with
// checksums worked out by hand (XOR of the body's bytes) decoded exactly; every encoder's
// line decoded back; line noise (a flipped byte, a cut line, random bytes, an overlong run)
// counted and skipped while the lines around it still decode.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "sensors/PanTilt.hpp"

namespace traverse::sensors {
namespace {

std::vector<PanTiltMessage> parse(PanTiltParser& p, const std::string& s) {
  return p.feed(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

TEST(PanTiltProtocol, HandWrittenLinesDecodeExactly) {
  PanTiltParser p;
  const auto m = parse(p,
                       "R,TRAVERSE-PANTILT 1*08\r\n"
                       "S,0*4F\r\n"
                       "P,523,-4500,3000,120*78\r\n"
                       "P,3000,-9000,9000,255*4C\n"  // a bare "\n" ends a line too
                       "E,0,2*47\r\n"
                       "O,352.0,90.0*72\r\n"
                       "O,-12.5,-0.5*7C\r\n");
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(p.lines(), 7u);
  EXPECT_EQ(p.badChecksums() + p.badLines(), 0u);
  EXPECT_EQ(m[0].kind, PanTiltKind::Ready);
  EXPECT_EQ(m[0].text, "TRAVERSE-PANTILT 1");
  EXPECT_EQ(m[1].kind, PanTiltKind::StationStart);
  EXPECT_EQ(m[1].station, 0);
  EXPECT_EQ(m[2].kind, PanTiltKind::Point);
  EXPECT_EQ(m[2].point.rangeCm, 523);
  EXPECT_EQ(m[2].point.panCdeg, -4500);
  EXPECT_EQ(m[2].point.tiltCdeg, 3000);
  EXPECT_EQ(m[2].point.strength, 120);
  EXPECT_EQ(m[3].point.rangeCm, 3000);
  EXPECT_EQ(m[3].point.panCdeg, -9000);
  EXPECT_EQ(m[3].point.tiltCdeg, 9000);
  EXPECT_EQ(m[3].point.strength, 255);
  EXPECT_EQ(m[4].kind, PanTiltKind::StationEnd);
  EXPECT_EQ(m[4].points, 2);
  EXPECT_EQ(m[5].kind, PanTiltKind::Odometry);
  EXPECT_EQ(m[5].odometry.distanceDcm, 3520);
  EXPECT_EQ(m[5].odometry.angleDdeg, 900);
  EXPECT_EQ(m[5].odometry.text(), "O,352.0,90.0");  // the simulator's packet text
  EXPECT_EQ(m[6].odometry.distanceDcm, -125);
  EXPECT_EQ(m[6].odometry.angleDdeg, -5);
  EXPECT_EQ(m[6].odometry.text(), "O,-12.5,-0.5");
}

TEST(PanTiltProtocol, HostCommandsAndEncodersRoundTrip) {
  EXPECT_EQ(panTiltModes(true, true), "M,SO*7D\r\n");
  EXPECT_EQ(panTiltStart(), "G*47\r\n");
  EXPECT_EQ(encodePanTilt(PanTiltPoint{523, -4500, 3000, 120}), "P,523,-4500,3000,120*78\r\n");
  PanTiltParser p;
  const auto m =
      parse(p, panTiltModes(true, false) + panTiltModes(false, true) + panTiltModes(false, false) +
                   panTiltStart() + encodePanTilt(PanTiltOdometry{-3, 35999}) +
                   panTiltStationEnd(12, 16471));
  ASSERT_EQ(m.size(), 6u);
  EXPECT_TRUE(m[0].scan && !m[0].odometryOn);
  EXPECT_TRUE(!m[1].scan && m[1].odometryOn);
  EXPECT_TRUE(!m[2].scan && !m[2].odometryOn);
  EXPECT_EQ(m[3].kind, PanTiltKind::Start);
  EXPECT_EQ(m[4].odometry.text(), "O,-0.3,3599.9");
  EXPECT_EQ(m[5].station, 12);
  EXPECT_EQ(m[5].points, 16471);
}

TEST(PanTiltProtocol, LineNoiseIsCountedAndSkipped) {
  PanTiltParser p;
  std::string s = "P,523,-4500,3000,120*79\r\n";  // checksum off by one bit
  s += "P,523,-4500,3000,121*78\r\n";             // a digit changed: the sum no longer holds
  s += "P,523,-45";                               // cut, then the next line
  s += "S,0*4F\r\n";                              // ... merges into one bad line
  s += "P,99999,0,0,0*" + panTiltLine("P,99999,0,0,0").substr(14, 2) + "\r\n";  // out of range
  s += std::string(300, 'x') + "\r\n";                                          // an overlong run
  s += "P,523,-4500,3000,120\r\n";                                              // no checksum
  s += "E,0,2*47\r\n";  // and a good line after all of it
  const auto m = parse(p, s);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].kind, PanTiltKind::StationEnd);
  EXPECT_EQ(p.badChecksums(), 3u);  // two damaged sums and the merged line's
  EXPECT_EQ(p.badLines(), 3u);      // out of range, overlong, no checksum
  // Random bytes between good lines: never more good lines than were sent, the good line
  // after a newline always decodes.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  PanTiltParser q;
  std::size_t decoded = 0;
  for (int k = 0; k < 200; ++k) {
    std::string noise(37, '\0');
    for (auto& c : noise) c = static_cast<char>(byte(rng));
    decoded += parse(q, noise + "\r\n" + panTiltStationStart(k)).size();
  }
  EXPECT_EQ(decoded, 200u);
}

}  // namespace
}  // namespace traverse::sensors
