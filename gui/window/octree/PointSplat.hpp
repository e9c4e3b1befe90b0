#pragma once
// Draws points as square splats into a colour and depth image on the CPU, the way GL draws
// non-smooth points (a pointSize x pointSize square of pixels around the projected centre,
// the nearest depth wins, a point whose centre is outside the view volume is not drawn).
//
// Why: with software GL (Mesa llvmpipe) every point is a primitive of its own, set up,
// binned and rasterised at about 0.5 us of CPU (bench_gui_view --ept: 716 k points, a
// 340-700 ms still frame); here a point costs a projection and 4 depth tests, ~0.1 us of
// CPU with both threads projecting every point (the same view: 77-91 ms). The image goes
// to the screen as one textured quad that writes depth (SplatProp), so other props, EDL and
// clipping see the points as before.
//
// Frames: `clipFromLocal` maps a point of a set (float, its own frame) to GL clip coordinates
// (x, y, z in -w..w); window pixels count from the bottom-left as in GL, depth is 0 (near)
// to 1 (far). Threading: splat() runs on the caller's thread plus (threads - 1) helpers, each
// drawing its own bands of rows; the result does not depend on the thread count.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace traverse::gui {

struct SplatSet {
  const Eigen::Vector3f* points = nullptr;
  const std::uint32_t* rgba = nullptr;  // one RGBA word a point (byte 0 red); null: `plain`
  std::size_t count = 0;
  Eigen::Matrix4f clipFromLocal = Eigen::Matrix4f::Identity();
  // Points with hidePlane.head<3>().dot(p) + hidePlane.w() < 0 are not drawn (p local).
  Eigen::Vector4f hidePlane = Eigen::Vector4f(0, 0, 0, 1);
};

struct SplatSettings {
  int width = 0, height = 0;  // [px] the viewport
  int pointSize = 2;          // [px] edge of a point's square, >= 1
  std::uint32_t plain = 0;    // RGBA of the sets without colours
  int threads = 2;            // >= 1
};

struct SplatPixel {
  float depth;         // 1 where nothing drawn
  std::uint32_t rgba;  // 0 where nothing drawn
};

struct SplatImage {
  int width = 0, height = 0;
  std::vector<SplatPixel> pixels;  // width x height, rows bottom-up (depth and colour side by
                                   // side: a depth test and its write touch one cache line)
  // The rows [rowMin, rowMax] and columns [colMin, colMax] drawn (empty: rowMin > rowMax).
  int rowMin = 0, rowMax = -1, colMin = 0, colMax = -1;
};

// Clears `image` to the viewport's size and draws every set into it.
void splat(const std::vector<SplatSet>& sets, const SplatSettings& settings, SplatImage& image);

}  // namespace traverse::gui
