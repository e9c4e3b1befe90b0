#include "CloudTestUtil.hpp"

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "TestData.hpp"

namespace traverse::test {

PointCloud makeRoomCloud(std::size_t n, const Eigen::Vector3d& origin, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.005f);
  PointCloud c;
  c.origin = origin;
  c.scalarName = "distance";
  c.positions.resize(n);
  c.setFields(kIntensity | kRing | kTime | kPoseId | kLabel | kPlaneId | kScalar | kColor);
  for (std::size_t i = 0; i < n; ++i) {
    const int wall = static_cast<int>(rng() % 6);
    float x = 12.0f * u(rng), y = 8.0f * u(rng), z = 3.0f * u(rng);
    if (wall == 0) x = 0.0f;
    if (wall == 1) x = 12.0f;
    if (wall == 2) y = 0.0f;
    if (wall == 3) y = 8.0f;
    if (wall == 4) z = 0.0f;
    if (wall == 5) z = 3.0f;
    c.positions[i] = {x - 6.0f + noise(rng), y - 4.0f + noise(rng), z + noise(rng)};
    c.intensity[i] = std::round(255.0f * u(rng));
    c.ring[i] = static_cast<std::uint16_t>(rng() % 16);
    c.time[i] = 0.1f * static_cast<float>(i) / static_cast<float>(n);
    c.poseId[i] = static_cast<std::uint32_t>(i / 1000);
    c.label[i] = static_cast<std::uint16_t>(wall < 4 ? 6 : (wall == 4 ? 2 : 7));
    c.planeId[i] = wall == 5 && i % 7 == 0 ? -1 : wall;
    c.scalar[i] = 0.001f * static_cast<float>(rng() % 10000);
    c.color[i] = {static_cast<std::uint8_t>(rng() % 256), static_cast<std::uint8_t>(rng() % 256),
                  static_cast<std::uint8_t>(rng() % 256)};
  }
  return c;
}

std::map<std::string, double> lasReference(const std::string& path) {
  std::string out;
  const std::string script = sourceDir() + "/tests/engine/io/cloud/las_reference.py";
  std::map<std::string, double> facts;
  if (runCommand("/usr/bin/python3 " + script + " '" + path + "'", &out) != 0) return facts;
  std::istringstream ss(out);
  for (std::string line; std::getline(ss, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) facts[line.substr(0, eq)] = std::stod(line.substr(eq + 1));
  }
  return facts;
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace traverse::test
