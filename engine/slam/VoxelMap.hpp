#pragma once
// Points of one sweep and the voxel-hash map SLAM registers them against.
//
// Frames: a SweepPoints is in the sensor frame at the sweep's start (the header stamp) once
// deskewed; a VoxelMap is in the map (world) frame. Neither is thread-safe for writing;
// const queries may run concurrently.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include "spatial/KeyIndex.hpp"
#include "spatial/VoxelKey.hpp"

namespace traverse::slam {

struct SweepPoints {
  std::vector<Eigen::Vector3f> points;   // [m]
  std::vector<float> time;               // [s] from the sweep start (empty after deskew ok)
  std::vector<Eigen::Vector3f> normals;  // unit normals; zero = no plane (angular point)
  std::size_t size() const { return points.size(); }
};

// Keeps the first point of every `voxel`-sized cell (with its time and normal).
SweepPoints voxelDownsample(const SweepPoints& in, double voxel);

// Motion correction: `motion` is T_start_next, the sensor's motion over `period` seconds
// (start of this sweep to start of the next). A point measured at time t is moved into the
// frame at the sweep start by the pose interpolated at t / period (slerp + linear), so the
// circle the driver reports becomes the spiral the sensor really swept. `reference` picks
// the frame the result is in: 0 the sweep start, 0.5 the middle of the sweep (registering in
// the middle frame keeps an error of `motion` from shifting the sweep as a whole, which
// would otherwise feed back into the next motion estimate as an alternating error).
SweepPoints deskew(const SweepPoints& in, const Eigen::Isometry3d& motion, double period,
                   double reference = 0.0);

// Pose at fraction s of `motion` (0: identity, 1: motion).
Eigen::Isometry3d interpolateMotion(const Eigen::Isometry3d& motion, double s);

// Voxel-hash map: at most `maxPerVoxel` points per cell of `voxel` metres. Every cell keeps
// the first and second moments of ALL points inserted into it (many sweeps fill in what one
// VLP-16 sweep leaves between its rings) and its PCA plane: the normal is the direction of
// least spread when the cell's points are flat (and not a single line); zero otherwise.
class VoxelMap {
 public:
  VoxelMap(double voxel, int maxPerVoxel);

  void insert(const SweepPoints& sweep, const Eigen::Isometry3d& T_map_sensor);
  void removeFar(const Eigen::Vector3d& centre, double radius);  // drops whole voxels
  void clear() {
    cells_.clear();
    blocks_.clear();
    overflow_.clear();
    index_.clear();
    count_ = 0;
  }

  struct Hit {
    bool found = false;
    Eigen::Vector3f point = Eigen::Vector3f::Zero();
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
    float distance = 0.0f;
  };
  // Nearest map point within maxDistance, with its cell's plane normal (searches the cells
  // the sphere of radius maxDistance around q touches).
  Hit nearest(const Eigen::Vector3f& q, float maxDistance) const;

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  double voxel() const { return voxel_; }

 private:
  // A cell's moments (cold: read when points are added). Its normal and first points live
  // in blocks_, stride_ entries per cell: the normal, then up to kBlockPoints points, the
  // unused ones kEmpty; a query reads one block after one probe of index_. A map allowing
  // more points per voxel (an exact index) keeps the rest in overflow_, by cell.
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    std::uint32_t count = 0;  // points inserted
    std::uint32_t kept = 0;   // points stored in its block
  };
  void fitPlane(std::uint32_t cell);
  // nearest() over every cell of the box around q, in x, y, z order (radii over 3.5 voxels).
  Hit nearestInBox(const Eigen::Vector3f& q, float maxDistance) const;
  double voxel_;
  int maxPerVoxel_;
  std::size_t stride_;
  std::vector<Cell> cells_;               // by index_'s dense index
  std::vector<Eigen::Vector3f> blocks_;   // by cell, stride_ each
  std::vector<std::vector<Eigen::Vector3f>> overflow_;  // by cell, when maxPerVoxel > block
  spatial::KeyIndex index_;               // packVoxel key -> cell
  std::size_t count_ = 0;
};

using spatial::packVoxel;

// One point per `voxel`-sized cell of the map, the first offered (the thinning of cloud.ply).
// Cells are bits of 16 x 16 x 16-cell bricks found by one hash probe per point: points of one
// sweep fall into few bricks, so a take touches memory the last ones did (a table of every
// cell, millions at 2 cm, misses the cache on each). The cell of p is the same integer cell
// as packVoxel's grids use.
class FirstPerVoxel {
 public:
  explicit FirstPerVoxel(double voxel) : voxel_(voxel) {}
  // True when p's cell had no point yet (p is then its point).
  bool take(const Eigen::Vector3f& p) {
    const auto cell = [&](float c) { return static_cast<int>(std::floor(c / voxel_)); };
    const int x = cell(p.x()), y = cell(p.y()), z = cell(p.z());
    // Arithmetic shifts and masks: floor division and remainder by 16, also below zero.
    const std::uint64_t brick = packVoxel(x >> kBrickBits, y >> kBrickBits, z >> kBrickBits);
    if (brick != lastBrick_ || bricks_.empty()) {
      const auto [b, added] = index_.insert(brick);
      if (added) bricks_.emplace_back();
      last_ = &bricks_[b];
      lastBrick_ = brick;
    }
    const unsigned bit = (static_cast<unsigned>(x & kBrickMask) << (2 * kBrickBits)) |
                         (static_cast<unsigned>(y & kBrickMask) << kBrickBits) |
                         static_cast<unsigned>(z & kBrickMask);
    std::uint64_t& word = (*last_)[bit >> 6];
    const std::uint64_t mask = std::uint64_t{1} << (bit & 63);
    if (word & mask) return false;
    word |= mask;
    return true;
  }
  void reserve(std::size_t cells) { index_.reserve(cells / 64); }

 private:
  static constexpr int kBrickBits = 4, kBrickMask = (1 << kBrickBits) - 1;
  using Brick = std::array<std::uint64_t, (1u << (3 * kBrickBits)) / 64>;
  double voxel_;
  spatial::KeyIndex index_;  // brick key -> bricks_
  std::deque<Brick> bricks_;  // a deque: the brick last_ points to never moves
  std::uint64_t lastBrick_ = 0;
  Brick* last_ = nullptr;
};

}  // namespace traverse::slam
