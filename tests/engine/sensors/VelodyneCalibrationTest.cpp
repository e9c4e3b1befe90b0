// Calibration YAML of the ROS velodyne driver: parsing, built-in tables, and the corrections
// applied as the driver documents them.
#include "sensors/VelodyneCalibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "RawPcap.hpp"
#include "TestData.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::sensors {
namespace {

std::string calibPath(const std::string& f) { return test::realData("velodyne/calib/" + f); }

void expectSameAngles(const VelodyneCalibration& a, const VelodyneCalibration& b, double tol) {
  ASSERT_EQ(a.laserCount(), b.laserCount());
  for (std::size_t i = 0; i < a.laserCount(); ++i) {
    EXPECT_NEAR(a.lasers[i].vertCorrection, b.lasers[i].vertCorrection, tol) << "laser " << i;
    EXPECT_NEAR(a.lasers[i].rotCorrection, b.lasers[i].rotCorrection, tol) << "laser " << i;
    EXPECT_EQ(a.lasers[i].ring, b.lasers[i].ring) << "laser " << i;
  }
}

TEST(VelodyneCalibration, RosFilesMatchTheManualTables) {
  auto vlp16 = loadVelodyneCalibration(calibPath("VLP16db.yaml"));
  ASSERT_TRUE(vlp16.ok()) << vlp16.error().message;
  EXPECT_DOUBLE_EQ(vlp16->distanceResolution, 0.002);
  expectSameAngles(*vlp16, VelodyneCalibration::vlp16(), 1e-12);
  EXPECT_TRUE(vlp16->lasers[0].twoPointCorrection);
  EXPECT_EQ(vlp16->lasers[0].ring, 0);   // -15°
  EXPECT_EQ(vlp16->lasers[1].ring, 8);   // +1°
  EXPECT_EQ(vlp16->lasers[15].ring, 15); // +15°

  auto hdl = loadVelodyneCalibration(calibPath("32db.yaml"));
  ASSERT_TRUE(hdl.ok()) << hdl.error().message;
  expectSameAngles(*hdl, VelodyneCalibration::hdl32e(), 1e-4);  // manual gives 0.01°

  auto vlp32 = loadVelodyneCalibration(calibPath("VeloView-VLP-32C.yaml"));
  ASSERT_TRUE(vlp32.ok()) << vlp32.error().message;
  expectSameAngles(*vlp32, VelodyneCalibration::vlp32c(), 1e-4);
}

TEST(VelodyneCalibration, RejectsBrokenFiles) {
  EXPECT_EQ(loadVelodyneCalibration("/nonexistent/x.yaml").error().kind, ErrorKind::Io);
  auto bad = parseVelodyneCalibration("lasers:\n- {laser_id: 0, vert_correction: abc}\n", "c.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("c.yaml: line 2"), std::string::npos) << bad.error().message;
  auto few = parseVelodyneCalibration("lasers:\n- {laser_id: 0, vert_correction: 0.1}\n", "c.yaml");
  EXPECT_EQ(few.error().kind, ErrorKind::Format);
  EXPECT_FALSE(parseVelodyneCalibration("num_lasers: 16\n", "c.yaml").ok());
}

// Per-laser corrections change the point exactly as the driver's equations say.
TEST(VelodyneCalibration, CorrectionsFollowTheDriverEquations) {
  std::string yaml = "lasers:\n";
  const double rot = 0.05, vertOff = 0.03, horizOff = 0.02, distCorr = 0.1;
  for (int i = 0; i < 16; ++i) {
    const double elev = VelodyneCalibration::vlp16().lasers[static_cast<std::size_t>(i)].vertCorrection;
    yaml += "- {laser_id: " + std::to_string(i) + ", vert_correction: " + std::to_string(elev) +
            ", rot_correction: " + std::to_string(rot) + ", dist_correction: " +
            std::to_string(distCorr) + ", vert_offset_correction: " + std::to_string(vertOff) +
            ", horiz_offset_correction: " + std::to_string(horizOff) + "}\n";
  }
  yaml += "num_lasers: 16\ndistance_resolution: 0.002\n";
  auto cal = parseVelodyneCalibration(yaml, "test.yaml");
  ASSERT_TRUE(cal.ok()) << cal.error().message;
  EXPECT_FALSE(cal->lasers[3].twoPointCorrection);

  std::vector<std::uint8_t> packet;
  for (auto& d : test::rawDatagrams(test::realData("velodyne/vlp16_gps_mrpt.pcap"))) {
    if (d.port == 2368) {
      packet = d.payload;
      break;
    }
  }
  ASSERT_EQ(packet.size(), 1206u);
  Vlp16DecoderConfig cfg;
  cfg.calibration = *cal;
  Vlp16Decoder corrected(cfg), plain;
  auto a = corrected.decodePacket(packet.data(), packet.size());
  auto b = plain.decodePacket(packet.data(), packet.size());
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), b->size());
  for (std::size_t i = 0; i < a->size(); i += 17) {
    const double elev = cal->lasers[a->laserId[i]].vertCorrection;
    const double R = b->distance[i] + distCorr;
    const double angle = a->azimuthDeg[i] * M_PI / 180.0 - rot;
    const double xy = R * std::cos(elev) - vertOff * std::sin(elev);
    const double right = xy * std::sin(angle) - horizOff * std::cos(angle);
    const double forward = xy * std::cos(angle) + horizOff * std::sin(angle);
    EXPECT_NEAR(a->xyz[i].x(), forward, 2e-4);
    EXPECT_NEAR(a->xyz[i].y(), -right, 2e-4);
    EXPECT_NEAR(a->xyz[i].z(), R * std::sin(elev) + vertOff * std::cos(elev), 2e-4);
    EXPECT_NEAR(a->distance[i], R, 1e-5);
  }
}

}  // namespace
}  // namespace traverse::sensors
