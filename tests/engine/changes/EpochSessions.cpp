#include "EpochSessions.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "SimSessions.hpp"
#include "TestData.hpp"
#include "slam/Slam.hpp"

namespace traverse::test {
namespace fs = std::filesystem;

EpochSession seminarEpoch(int epoch) {
  sim::SimulationSettings s;
  s.seed = 1;
  s.rig = "backpack-vlp16";  // the SLAM does not process hokuyo-3 (three 2-D LiDARs) yet
  s.epoch = epoch;
  s.cameras.enabled = false;
  return slamSession("seminar-epochs", s);
}

EpochSession slamSession(const std::string& scene, const sim::SimulationSettings& s) {
  EpochSession out;
  out.session = simulatedSession(scene, s);
  out.slam = workDir() + "/changes-slam/" + fs::path(out.session).filename().string();
  std::error_code ec;
  if (fs::exists(out.slam + "/cloud.ply", ec)) return out;
  const std::string tmp = out.slam + ".tmp." + std::to_string(getpid());
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  slam::SlamConfig c;
  c.bagPath = out.session + "/recording.bag";
  auto r = slam::runSlam(c, tmp);
  if (!r.ok()) {
    ADD_FAILURE() << "SLAM of " << out.session << ": " << r.error().message;
    return out;
  }
  fs::rename(tmp, out.slam, ec);
  if (ec) fs::remove_all(tmp, ec);  // another process was first
  return out;
}

}  // namespace traverse::test
