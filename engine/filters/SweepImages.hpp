#pragma once
// What every beam of every sweep saw, kept compact for free-space tests: one range image per
// sweep (a row per ring, `azimuthBins` columns), in the sweep's sensor frame, with the pose
// that puts it in the map. A registered cloud keeps one point per voxel, so the beams of later
// sweeps that end on a surface already seen are gone from it; these images keep them. The
// reflection filter asks them whether the beams passed a spot after (or before) someone stood
// there.
//
//   filters::SweepImages images(sweepCount);
//   images.add(k, T_map_sensor, pointsInSensorFrame, rings);   // thread-safe for distinct k
//   if (auto b = images.beamNear(k, x)) { b->range, b->lateral ... }
//
// A pixel keeps its nearest return: when even that ends beyond a spot, the beam passed it.
// Memory: rows x azimuthBins x 4 bytes per sweep (115 kB for a VLP-16 at 1800 columns);
// beyond `maxBytes` only every k-th sweep is kept (k fixed at construction from the sweep
// count, so which sweeps are kept does not depend on the order they are added in).
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace traverse::filters {

class SweepImages {
 public:
  // sweepCount: the sweeps' indices are 0..sweepCount-1 (the origins of the reflection
  // filter); rowsHint: the sensor's ring count as far as known, for the memory budget.
  explicit SweepImages(std::size_t sweepCount, int azimuthBins = 1800, int rowsHint = 16,
                       std::size_t maxBytes = std::size_t{512} << 20);
  ~SweepImages();
  SweepImages(SweepImages&&) noexcept;
  SweepImages& operator=(SweepImages&&) noexcept;

  // Sweep k's points in its sensor frame (deskewed), each with its ring (row). Sweeps beyond
  // the budget's stride, an empty sweep or one without rings keep no image.
  void add(std::size_t k, const Eigen::Isometry3f& sensorToMap,
           const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint16_t>& ring);

  std::size_t sweepCount() const { return images_.size(); }
  bool has(std::size_t k) const { return k < images_.size() && images_[k] != nullptr; }
  // 1 when every sweep is kept, k when every k-th is.
  std::size_t stride() const { return stride_; }

  struct Beam {
    float range = 0;    // [m] where the beam nearest x's direction ended
    float distance = 0; // [m] from the sensor to x
    float lateral = 0;  // [m] how far from x that beam passed
    Eigen::Vector3f direction = Eigen::Vector3f::Zero();  // unit, sensor -> x, map frame
  };
  // The return of sweep k nearest the direction of map point x, or none (no image, no return
  // in that pixel, x within 0.3 m of the sensor, or no row passing within about `within`
  // metres of x: a quick answer for the many lookups that no beam passes near).
  std::optional<Beam> beamNear(std::size_t k, const Eigen::Vector3f& x,
                               float within = std::numeric_limits<float>::infinity()) const;

 private:
  struct Image;
  // What most lookups need, packed per sweep so a spot's few hundred lookups stay in cache:
  // the pose and the rows' mean elevations (rows = -1: no image; 0: more rows than fit).
  struct Quick {
    static constexpr int kRows = 16;
    float mapToSensor[12] = {};  // 3x4, row-major
    float maxTilt = 0;
    int rows = -1;
    float mean[kRows] = {};
  };
  int bins_;
  std::size_t stride_ = 1;
  std::vector<std::unique_ptr<Image>> images_;
  std::vector<Quick> quick_;
};

}  // namespace traverse::filters
