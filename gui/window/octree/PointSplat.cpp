#include "PointSplat.hpp"

#include <algorithm>
#include <cmath>

#include "core/Parallel.hpp"

namespace traverse::gui {
namespace {

constexpr int kBandRows = 16;  // rows are dealt to the threads in bands of this many

struct Extent {
  int rowMin = 1 << 30, rowMax = -1, colMin = 1 << 30, colMax = -1;
};

// Draws the rows whose owner is `part`.
Extent drawPart(const std::vector<SplatSet>& sets, const SplatSettings& s,
                const std::vector<std::uint8_t>& owner, SplatPixel* pixels, int part) {
  Extent e;
  const int size = std::max(1, s.pointSize);
  const float offset = 0.5f - 0.5f * static_cast<float>(size);  // first pixel: floor(x + offset)
  const float w2 = 0.5f * static_cast<float>(s.width), h2 = 0.5f * static_cast<float>(s.height);
  for (const SplatSet& set : sets) {
    const Eigen::Matrix4f& m = set.clipFromLocal;
    for (std::size_t i = 0; i < set.count; ++i) {
      const Eigen::Vector3f& p = set.points[i];
      const float w = m(3, 0) * p.x() + m(3, 1) * p.y() + m(3, 2) * p.z() + m(3, 3);
      const float cy = m(1, 0) * p.x() + m(1, 1) * p.y() + m(1, 2) * p.z() + m(1, 3);
      if (!(w > 0) || std::abs(cy) > w) continue;  // GL drops a point whose centre is outside
      const float y = (cy / w + 1.0f) * h2;
      const int yFirst = static_cast<int>(std::floor(y + offset));
      const int y0 = std::max(0, yFirst), y1 = std::min(s.height, yFirst + size);
      bool mine = false;
      for (int row = y0; row < y1; ++row) mine = mine || owner[std::size_t(row)] == part;
      if (!mine) continue;
      const float cx = m(0, 0) * p.x() + m(0, 1) * p.y() + m(0, 2) * p.z() + m(0, 3);
      const float cz = m(2, 0) * p.x() + m(2, 1) * p.y() + m(2, 2) * p.z() + m(2, 3);
      if (std::abs(cx) > w || std::abs(cz) > w) continue;
      if (set.hidePlane.head<3>().dot(p) + set.hidePlane.w() < 0) continue;
      const float x = (cx / w + 1.0f) * w2;
      const float depth = 0.5f * (cz / w + 1.0f);
      const int xFirst = static_cast<int>(std::floor(x + offset));
      const int x0 = std::max(0, xFirst), x1 = std::min(s.width, xFirst + size);
      if (x0 >= x1) continue;
      const std::uint32_t colour = set.rgba != nullptr ? set.rgba[i] : s.plain;
      for (int row = y0; row < y1; ++row) {
        if (owner[std::size_t(row)] != part) continue;
        SplatPixel* line = pixels + static_cast<std::ptrdiff_t>(row) * s.width;
        for (int col = x0; col < x1; ++col) {
          if (depth <= line[col].depth) line[col] = {depth, colour};  // GL_LEQUAL, as VTK
        }
        e.rowMin = std::min(e.rowMin, row);
        e.rowMax = std::max(e.rowMax, row);
      }
      e.colMin = std::min(e.colMin, x0);
      e.colMax = std::max(e.colMax, x1 - 1);
    }
  }
  return e;
}

}  // namespace

void splat(const std::vector<SplatSet>& sets, const SplatSettings& settings, SplatImage& image) {
  SplatSettings s = settings;
  s.threads = std::clamp(s.threads, 1, 255);
  s.width = std::max(0, s.width);
  s.height = std::max(0, s.height);
  const std::size_t pixels = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  image.width = s.width;
  image.height = s.height;
  image.rowMin = image.colMin = 0;
  image.rowMax = image.colMax = -1;
  image.pixels.assign(pixels, SplatPixel{1.0f, 0u});
  if (pixels == 0) return;
  std::vector<std::uint8_t> owner(static_cast<std::size_t>(s.height));
  for (int row = 0; row < s.height; ++row) {
    owner[std::size_t(row)] = static_cast<std::uint8_t>((row / kBandRows) % s.threads);
  }
  std::vector<Extent> extents(static_cast<std::size_t>(s.threads));
  SplatPixel* out = image.pixels.data();
  parallelFor(
      extents.size(),
      [&](std::size_t part) { extents[part] = drawPart(sets, s, owner, out, static_cast<int>(part)); },
      s.threads);
  Extent all;
  for (const Extent& e : extents) {
    all.rowMin = std::min(all.rowMin, e.rowMin);
    all.rowMax = std::max(all.rowMax, e.rowMax);
    all.colMin = std::min(all.colMin, e.colMin);
    all.colMax = std::max(all.colMax, e.colMax);
  }
  if (all.rowMax < all.rowMin) return;
  image.rowMin = all.rowMin;
  image.rowMax = all.rowMax;
  image.colMin = all.colMin;
  image.colMax = all.colMax;
}

}  // namespace traverse::gui
