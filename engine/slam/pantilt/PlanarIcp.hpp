#pragma once
// Point-to-plane ICP with three degrees of freedom (x, y, yaw) for the static pan-tilt rig:
// its platform stands level on the floor at one height (seed 001 scans even floors only),
// so a station differs from another by a translation in the floor plane and a heading.
//
//   auto target = PlanarTarget::build(mapPoints, mapNormals, 0.3);
//   auto fit = registerPlanar(sourcePoints, sourceNormals, *target, T_map_station0, {});
//
// Normals are unit vectors oriented towards the scanner that measured the point; a pair is
// used only when the normals agree (the two faces of a thin wall never match). Residual:
// n_target . (T p - q), Geman-McClure weighted. Frames: source points in the station frame,
// target and the result in the map frame. Deterministic, single-threaded.
#include <Eigen/Geometry>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace traverse::slam::pantilt {

// Nearest-neighbour look-ups on a hash grid of `cell`-sized cubes.
class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3f>& points, double cell);
  // Index of the nearest point within `radius`, or -1 (searches outwards ring by ring).
  long nearest(const Eigen::Vector3f& q, float radius) const;
  // Indices of all points within `radius`.
  void within(const Eigen::Vector3f& q, float radius, std::vector<std::size_t>& out) const;
  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  double cell() const { return cell_; }

 private:
  std::uint64_t keyOf(const Eigen::Vector3f& p, int dx, int dy, int dz) const;
  std::vector<Eigen::Vector3f> points_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

struct OrientedPoints {
  std::vector<Eigen::Vector3f> points;   // [m]
  std::vector<Eigen::Vector3f> normals;  // unit, towards the scanner; points without a plane
                                         // are dropped by estimateNormals()
  std::size_t size() const { return points.size(); }
};

// PCA normals over the neighbours within `radius`, kept when the neighbourhood is flat
// (smallest eigenvalue < `flatness` x the sum) and has >= 6 points; flipped towards `viewpoint`.
OrientedPoints estimateNormals(const std::vector<Eigen::Vector3f>& points, double radius,
                               const Eigen::Vector3f& viewpoint, double flatness = 0.05);

struct PlanarIcpSettings {
  std::vector<double> gates = {0.6, 0.3, 0.15, 0.08};  // [m] correspondence gate per stage
  int iterationsPerGate = 10;
  double kernel = 0.05;          // [m] Geman-McClure scale
  double normalAgreement = 0.8;  // min cos between the pair's normals
  double convergence = 1e-5;     // [m or rad] update size that ends a stage
};

struct PlanarIcpResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T_map_station
  std::size_t correspondences = 0;  // at the last iteration
  double rmse = 0.0;                // [m] point-to-plane, of the pairs within the last gate
  double fitness = 0.0;             // share of source points paired within the last gate
  // Smallest eigenvalue of the (x, y) block of the information matrix per pair: 0.5 when
  // walls face both horizontal directions evenly, -> 0 when only one direction is seen.
  double constraint = 0.0;
  int iterations = 0;
};

PlanarIcpResult registerPlanar(const OrientedPoints& source, const OrientedPoints& target,
                               const PointGrid& targetGrid, const Eigen::Isometry3d& initial,
                               const PlanarIcpSettings& settings = {});

}  // namespace traverse::slam::pantilt
