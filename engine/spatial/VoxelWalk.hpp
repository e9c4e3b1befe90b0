#pragma once
// The one ray walk over voxels (Amanatides & Woo): the cells of size 1 / inverse that the
// segment a -> b crosses, in order, a's cell first and b's last, each once. Used wherever a
// beam's way through a grid is needed (reflections' glass and people, change detection's free
// space). `visit(const Eigen::Vector3i& cell)` may return a bool: false stops the walk. Bounded: at most
// |end - start|_1 + 3 cells, whatever rounding does near cell faces.
#include <Eigen/Core>
#include <limits>
#include <type_traits>

#include "spatial/VoxelKey.hpp"

namespace traverse::spatial {

template <class Visit>
void walkVoxels(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float inverse, Visit&& visit) {
  const Eigen::Vector3f d = b - a;
  Eigen::Vector3i c = voxelOf(a, inverse);
  const Eigen::Vector3i end = voxelOf(b, inverse);
  const float h = 1.0f / inverse;
  int step[3];
  float tMax[3], tDelta[3];
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0) {
      step[k] = 1;
      tMax[k] = ((static_cast<float>(c[k]) + 1) * h - a[k]) / d[k];
      tDelta[k] = h / d[k];
    } else if (d[k] < 0) {
      step[k] = -1;
      tMax[k] = (static_cast<float>(c[k]) * h - a[k]) / d[k];
      tDelta[k] = -h / d[k];
    } else {
      step[k] = 0;
      tMax[k] = tDelta[k] = std::numeric_limits<float>::infinity();
    }
  }
  const int limit = (end - c).cwiseAbs().sum() + 3;
  for (int n = 0; n < limit; ++n) {
    const Eigen::Vector3i& cell = c;
    if constexpr (std::is_same_v<decltype(visit(cell)), bool>) {
      if (!visit(cell)) return;
    } else {
      visit(cell);
    }
    if (c == end) return;
    const int k = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
    if (tMax[k] > 1.0f) return;
    c[k] += step[k];
    tMax[k] += tDelta[k];
  }
}

}  // namespace traverse::spatial
