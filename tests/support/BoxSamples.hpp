#pragma once
// Noise-free samples of a box's six faces: furniture and rooms made of points, for tests that
// know their changes exactly (change detection, the window's Changes panel).
#include <Eigen/Core>
#include <vector>

namespace traverse::test {

// Appends to `pts` the faces of the box [lo, hi] sampled every `step` metres.
inline void addBoxFaces(std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& lo,
                        const Eigen::Vector3f& hi, float step = 0.03f) {
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (float a = lo[u]; a <= hi[u] + 1e-4f; a += step)
      for (float b = lo[v]; b <= hi[v] + 1e-4f; b += step)
        for (float side : {lo[axis], hi[axis]}) {
          Eigen::Vector3f p;
          p[axis] = side;
          p[u] = a;
          p[v] = b;
          pts.push_back(p);
        }
  }
}

}  // namespace traverse::test
