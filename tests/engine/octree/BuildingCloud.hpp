#pragma once
// A generated building cloud for the octree tests and benchmark: a storey of 5 x 5 m rooms
// (floor, ceiling, walls every 5 m) scaled to the point count so that the density stays
// that of a SLAM cloud (~2 cm spacing), 1 cm noise, 0.5 % stray points, with intensity, a
// colour from the surface, a time per point and a label (1 floor, 2 ceiling, 3 wall, 0 air).
// Generated in chunks so that 30 M points are written without holding them.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>

#include "core/PointCloud.hpp"

namespace traverse::test {

struct BuildingSize {
  float length = 40.0f, width = 20.0f, height = 3.0f;  // [m]
};

// About 25 points per m^2 of surface per... enough area for `points` at ~2 cm spacing.
inline BuildingSize buildingFor(std::size_t points) {
  const double area = double(points) * 0.0004;  // m^2 of surface at 2 cm spacing
  // Surface of an L x L/2 storey with rooms: floor + ceiling + walls ~ 2 * L^2/2 + ... ~ 1.6 L^2.
  const float l = static_cast<float>(std::max(10.0, std::sqrt(area / 1.6)));
  return {l, l / 2, 3.0f};
}

// Calls `sink` with chunks of at most `chunk` points; `seed` makes it reproducible.
inline void generateBuilding(std::size_t points, std::size_t chunk, std::uint32_t seed,
                             const std::function<void(const PointCloud&)>& sink) {
  const BuildingSize b = buildingFor(points);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  PointCloud c;
  c.origin = Eigen::Vector3d(431250.0, 4583120.0, 12.0);  // UTM-like coordinates
  std::size_t done = 0;
  while (done < points) {
    const std::size_t n = std::min(chunk, points - done);
    c.resize(n);
    c.setFields(kIntensity | kColor | kTime | kLabel);  // presence is length: after resize
    for (std::size_t i = 0; i < n; ++i) {
      float x = b.length * u(rng), y = b.width * u(rng), z = b.height * u(rng);
      const std::uint32_t what = rng() % 200;
      std::uint16_t label = 0;
      if (what < 60) {
        z = 0.0f, label = 1;
      } else if (what < 110) {
        z = b.height, label = 2;
      } else if (what < 155) {
        x = 5.0f * std::floor(x / 5.0f + 0.5f), label = 3;
      } else if (what < 199) {
        y = 5.0f * std::floor(y / 5.0f + 0.5f), label = 3;
      }
      Eigen::Vector3f p(x, y, z);
      if (label) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
      c.positions[i] = p;
      c.intensity[i] = std::floor(20.0f + 60.0f * float(label) + 30.0f * u(rng));
      c.color[i] = {std::uint8_t(80 * label), std::uint8_t(200 - 40 * label), std::uint8_t(rng() % 256)};
      c.time[i] = 0.001f * float(done + i) / 100.0f;
      c.label[i] = label;
    }
    sink(c);
    done += n;
  }
}

}  // namespace traverse::test
