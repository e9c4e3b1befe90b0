// rover-2d outputs: the 3D cloud of both scanners (seed 003 Eq. 5-7, split-and-merge
// densification), trajectory.tum, posetree.json and report.json.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "io/cloud/CloudFile.hpp"
#include "slam/internal/OutputFiles.hpp"
#include "slam/rover/RoverInternal.hpp"
#include "slam/rover/RoverSlam.hpp"

namespace traverse::slam::rover::internal {
namespace {

using slam::internal::keyframesOf;
using slam::internal::poseTreeJson;
using slam::internal::writeText;

using nlohmann::json;

Eigen::Isometry3d planar(const Pose2& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(p.x, p.y, 0.0));
  T.rotate(Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

// T_map_h(t): the tracked poses' corrections of the odometry (pose_k odom_k^-1), interpolated
// between scans and applied to the odometry at t (Eq. 7's 2D pose at any beam's time).
class PoseAtTime {
 public:
  PoseAtTime(const RoverInput& in, const std::vector<Pose2>& poses) : in_(in) {
    for (std::size_t k = 0; k < poses.size(); ++k) {
      stamps_.push_back(in.horizontal[k].stamp);
      corrections_.push_back(poses[k].compose(odometryAt(in.odometry, stamps_.back()).inverse()));
    }
  }
  Pose2 operator()(double t) const {
    const auto it = std::upper_bound(stamps_.begin(), stamps_.end(), t);
    Pose2 c;
    if (it == stamps_.begin()) {
      c = corrections_.front();
    } else if (it == stamps_.end()) {
      c = corrections_.back();
    } else {
      const std::size_t b = static_cast<std::size_t>(it - stamps_.begin()), a = b - 1;
      const double f = (t - stamps_[a]) / (stamps_[b] - stamps_[a]);
      const Pose2& A = corrections_[a];
      const Pose2& B = corrections_[b];
      c = {A.x + f * (B.x - A.x), A.y + f * (B.y - A.y),
           A.yaw + f * std::atan2(std::sin(B.yaw - A.yaw), std::cos(B.yaw - A.yaw))};
    }
    return c.compose(odometryAt(in_.odometry, t));
  }
  std::size_t scanAt(double t) const {  // the horizontal scan whose period holds t
    const auto it = std::upper_bound(stamps_.begin(), stamps_.end(), t);
    return it == stamps_.begin() ? 0 : static_cast<std::size_t>(it - stamps_.begin()) - 1;
  }

 private:
  const RoverInput& in_;
  std::vector<double> stamps_;
  std::vector<Pose2> corrections_;
};

// Voxel centroids in first-touch order (keyframe order, since scans come in time order).
class VoxelCloud {
 public:
  explicit VoxelCloud(double voxel) : voxel_(voxel) {}
  void add(const Eigen::Vector3d& p, std::uint32_t keyframe) {
    const auto key = (static_cast<std::uint64_t>(static_cast<std::int64_t>(
                          std::floor(p.x() / voxel_)) & 0x1fffff) << 42) |
                     (static_cast<std::uint64_t>(static_cast<std::int64_t>(
                          std::floor(p.y() / voxel_)) & 0x1fffff) << 21) |
                     (static_cast<std::uint64_t>(static_cast<std::int64_t>(
                          std::floor(p.z() / voxel_)) & 0x1fffff));
    auto [it, fresh] = index_.try_emplace(key, sums_.size());
    if (fresh) {
      sums_.emplace_back(Eigen::Vector3d::Zero());
      counts_.push_back(0);
      keyframes_.push_back(keyframe);
    }
    sums_[it->second] += p;
    ++counts_[it->second];
  }
  PointCloud cloud() const {
    PointCloud c;
    c.setFields(kPoseId);
    for (std::size_t i = 0; i < sums_.size(); ++i) {
      c.positions.push_back((sums_[i] / counts_[i]).cast<float>());
      c.poseId.push_back(keyframes_[i]);
    }
    return c;
  }
  std::size_t size() const { return sums_.size(); }

 private:
  double voxel_;
  std::unordered_map<std::uint64_t, std::size_t> index_;
  std::vector<Eigen::Vector3d> sums_;
  std::vector<int> counts_;
  std::vector<std::uint32_t> keyframes_;
};

// Seed 003's 2D floor plan: the horizontal scanner's beams placed with the tracked poses on a
// grid of `kPlanCell`, each beam weighted by 1 / sigma^2 of its range (sigma = the A1's 1 %).
// A cell is drawn (at its weighted mean) when its weight is at least kPlanKeep of the largest
// within kPlanRadius: the near views of a wall win over the far, noisy ones, and where only
// far views exist the ridge of their band is kept. The 1 % noise makes a wall seen from up
// to 6 m a 25 cm band in cloud.ply's scan plane; on the plan it is a few centimetres wide.
class FloorPlan {
 public:
  void add(const Eigen::Vector2d& p, double range, const MatchSettings& m) {
    const double sigma = std::max(m.minSigma, m.rangeNoise * range);
    points_.push_back({p, 1.0 / (sigma * sigma)});
  }
  PointCloud cloud() const {
    PointCloud c;
    c.setFields(kScalar);
    c.scalarName = "weight";
    if (points_.empty()) return c;
    Eigen::Vector2d lo = points_.front().p, hi = lo;
    for (const auto& q : points_) lo = lo.cwiseMin(q.p), hi = hi.cwiseMax(q.p);
    const int nx = static_cast<int>((hi.x() - lo.x()) / kPlanCell) + 1;
    const int ny = static_cast<int>((hi.y() - lo.y()) / kPlanCell) + 1;
    std::vector<Eigen::Vector3d> cells(static_cast<std::size_t>(nx) * ny,
                                       Eigen::Vector3d::Zero());
    auto at = [&](int x, int y) -> Eigen::Vector3d& { return cells[std::size_t(y) * nx + x]; };
    for (const auto& q : points_) {
      const int x = static_cast<int>((q.p.x() - lo.x()) / kPlanCell);
      const int y = static_cast<int>((q.p.y() - lo.y()) / kPlanCell);
      at(x, y) += Eigen::Vector3d(q.w * q.p.x(), q.w * q.p.y(), q.w);
    }
    // Largest weight within the square window (separable: rows, then columns).
    const int r = static_cast<int>(std::ceil(kPlanRadius / kPlanCell));
    std::vector<double> rows(cells.size(), 0.0), window(cells.size(), 0.0);
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        double m = 0;
        for (int d = std::max(0, x - r); d <= std::min(nx - 1, x + r); ++d) {
          m = std::max(m, at(d, y).z());
        }
        rows[std::size_t(y) * nx + x] = m;
      }
    }
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        double m = 0;
        for (int d = std::max(0, y - r); d <= std::min(ny - 1, y + r); ++d) {
          m = std::max(m, rows[std::size_t(d) * nx + x]);
        }
        window[std::size_t(y) * nx + x] = m;
      }
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const auto& s = cells[i];
      if (s.z() <= 0 || s.z() < kPlanKeep * window[i]) continue;
      c.positions.emplace_back(static_cast<float>(s.x() / s.z()),
                               static_cast<float>(s.y() / s.z()), 0.0f);
      c.scalar.push_back(static_cast<float>(s.z()));
    }
    return c;
  }

 private:
  static constexpr double kPlanCell = 0.02, kPlanRadius = 0.15, kPlanKeep = 0.3;
  struct Weighted {
    Eigen::Vector2d p;
    double w;
  };
  std::vector<Weighted> points_;
};

// cloud.ply keeps the near views of a surface: a beam is dropped when a beam at most
// 1 / kKeepRatio of its range (less kKeepMargin) landed within a kCell of it. The A1's 1 %
// noise makes a wall seen from 4 m a +-4 cm band beside the +-2.5 cm of its view from 2.5 m
// (a survey driven out and back sees most walls from both), which would blur its line.
class NearestViews {
 public:
  void add(const Eigen::Vector3d& p, double range) {
    auto [it, added] = nearest_.try_emplace(key(cellOf(p)), static_cast<float>(range));
    if (!added) it->second = std::min(it->second, static_cast<float>(range));
  }
  bool keeps(const Eigen::Vector3d& p, double range) const {
    const Eigen::Vector3i c = cellOf(p);
    float best = static_cast<float>(range);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = nearest_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it != nearest_.end()) best = std::min(best, it->second);
        }
      }
    }
    return range <= best / kKeepRatio + kKeepMargin;
  }

 private:
  static constexpr double kCell = 0.1, kKeepRatio = 0.7, kKeepMargin = 0.1;
  static Eigen::Vector3i cellOf(const Eigen::Vector3d& p) {
    return (p / kCell).array().floor().cast<int>();
  }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    auto u = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffff; };
    return u(c.x()) | (u(c.y()) << 21) | (u(c.z()) << 42);
  }
  std::unordered_map<std::uint64_t, float> nearest_;
};

// The profile's valid beams (scanner 2D frame, raw) with their beam indices.
void profile(const Scan& scan, const RoverSettings& s, std::vector<Eigen::Vector2d>& pts,
             std::vector<double>& beams) {
  pts.clear();
  beams.clear();
  const double lo = std::max(s.minRange, scan.rangeMin);
  const double hi = std::min({s.maxRange, s.cloudMaxRange, static_cast<double>(scan.rangeMax)});
  for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
    const double r = scan.ranges[b];
    if (!std::isfinite(r) || r < lo || r > hi) continue;
    const double a = scan.angleMin + static_cast<double>(b) * scan.angleIncrement;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
    beams.push_back(static_cast<double>(b));
  }
}

double beamOf(const std::vector<double>& beams, double fractional) {
  const auto i = static_cast<std::size_t>(std::floor(fractional));
  if (i + 1 >= beams.size()) return beams[std::min(i, beams.size() - 1)];
  const double f = fractional - static_cast<double>(i);
  return beams[i] + f * (beams[i + 1] - beams[i]);
}

}  // namespace

Status writeRoverOutputs(const RoverInput& in, const SlamConfig& c, const RoverSettings& s,
                         const std::vector<Pose2>& poses, const std::string& outDir,
                         SlamResult& result, AssemblyStats& stats,
                         const Progress& progress) {
  for (std::size_t k = 0; k < poses.size(); ++k) {
    result.trajectory.add(StampedPose::fromTransform(in.horizontal[k].stamp, planar(poses[k])));
  }
  auto keyframes = keyframesOf(result.trajectory, c);
  std::vector<std::uint32_t> keyframeOfScan(poses.size(), 0);
  for (const auto& kf : keyframes) {
    for (std::size_t k = kf.firstSweep; k <= kf.lastSweep; ++k) keyframeOfScan[k] = kf.id;
  }
  const PoseAtTime poseAt(in, poses);
  VoxelCloud voxels(c.cloudVoxel);
  NearestViews near;
  struct Placed {
    Eigen::Vector3d p;
    float range;
    std::uint32_t keyframe;
  };
  std::vector<Placed> beamsOut;
  FloorPlan plan;
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> beams;
  stats.measured = stats.densified = 0;
  // Both scanners in time order so each keyframe's voxels come out contiguous.
  std::size_t h = 0, v = 0;
  const std::size_t total = in.horizontal.size() + in.vertical.size();
  while (h < in.horizontal.size() || v < in.vertical.size()) {
    const bool horizontal = v >= in.vertical.size() ||
                            (h < in.horizontal.size() &&
                             in.horizontal[h].stamp <= in.vertical[v].stamp);
    const Scan& scan = horizontal ? in.horizontal[h++] : in.vertical[v++];
    if ((h + v) % 32 == 0) {
      if (progress.cancelled()) return Error::cancelled();
      progress.child(0.0, 0.8).report(static_cast<double>(h + v) / total, "assembling 3D");
    }
    profile(scan, s, pts, beams);
    const auto segments = splitAndMerge(pts, s.splitMerge);
    const auto dense = densify(pts, segments, s.inserts);
    const Eigen::Isometry3d scanner =
        horizontal ? Eigen::Isometry3d::Identity() : in.horizontalFromVertical;
    for (const auto& d : dense) {
      const double time = scan.stamp + beamOf(beams, d.beam) * scan.timeIncrement;
      const Eigen::Vector3d p =
          planar(poseAt(time)) * (scanner * Eigen::Vector3d(d.position.x(), d.position.y(), 0));
      const std::size_t k = std::min(poseAt.scanAt(time), poses.size() - 1);
      const double range = d.position.norm();
      near.add(p, range);
      beamsOut.push_back({p, static_cast<float>(range), keyframeOfScan[k]});
      if (horizontal && !d.inserted) plan.add(p.head<2>(), range, s.match);
      ++(d.inserted ? stats.densified : stats.measured);
    }
  }
  for (const auto& b : beamsOut) {
    if (near.keeps(b.p, b.range)) voxels.add(b.p, b.keyframe);
  }
  PointCloud cloud = voxels.cloud();
  // Keyframe point ranges (voxels are in first-touch order: ids never decrease).
  for (auto& kf : keyframes) kf.firstPoint = kf.pointCount = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& kf = keyframes[cloud.poseId[i]];
    if (kf.pointCount == 0) kf.firstPoint = i;
    kf.pointCount = i + 1 - kf.firstPoint;
  }
  const std::string tum = outDir + "/trajectory.tum", ply = outDir + "/cloud.ply",
                    tree = outDir + "/posetree.json";
  TRAVERSE_TRY(writeTum(tum, result.trajectory));
  TRAVERSE_TRY(writeCloudFile(ply, cloud, {}, progress.child(0.8, 0.95)));
  const std::string planPly = outDir + "/floorplan.ply";
  TRAVERSE_TRY(writeCloudFile(planPly, plan.cloud(), {}, progress.child(0.95, 1.0)));
  TRAVERSE_TRY(writeText(tree, poseTreeJson(keyframes, {"map (horizontal scanner frame at "
                                                        "the first processed scan)",
                                                        "T_map_laser_horizontal",
                                                        in.horizontalTopic})));
  result.keyframes = std::move(keyframes);
  result.report.cloudPoints = cloud.size();
  result.report.files = {tum, ply, planPly, tree};
  return {};
}

Status writeRoverReport(const RoverInput& in, const SlamConfig& c, const RoverSettings& s,
                        const std::string& outDir, const SlamReport& report,
                        const AssemblyStats& stats) {
  json j = json::parse(reportJson(report, c));
  const auto& m = s.match;
  const auto& sm = s.splitMerge;
  const auto& T = in.horizontalFromVertical;
  const Eigen::Quaterniond q(T.linear());
  j["rover"] = {
      {"horizontalTopic", in.horizontalTopic},
      {"verticalTopic", in.verticalTopic},
      {"odometryTopic", in.odometryTopic},
      {"horizontalScans", in.horizontal.size()},
      {"verticalScans", in.vertical.size()},
      {"extrinsics", {{"source", in.extrinsicsSource},
                      {"horizontalFrame", in.horizontalFrame},
                      {"verticalFrame", in.verticalFrame},
                      {"horizontalFromVertical",
                       {{"translation", {T.translation().x(), T.translation().y(),
                                         T.translation().z()}},
                        {"quaternion", {q.x(), q.y(), q.z(), q.w()}}}},
                      {"warnings", in.extrinsicsWarnings}}},
      {"points", {{"measured", stats.measured}, {"densified", stats.densified}}},
      {"loops", {{"enabled", s.closeLoops}, {"keyframes", stats.loop.keyframes},
                 {"links", stats.loop.links}, {"rejected", stats.loop.rejected},
                 {"maxShift", stats.loop.maxShift},
                 {"maxYawShiftDeg", stats.loop.maxYawShift * 180 / M_PI},
                 {"keyframeDistance", s.loop.keyframeDistance},
                 {"linkRadius", s.loop.linkRadius}, {"minFitness", s.loop.minFitness}}},
      {"match", {{"cell", m.cell}, {"normalRadius", m.normalRadius},
                 {"gateStart", m.gateStart}, {"gateEnd", m.gateEnd},
                 {"iterations", m.iterations}, {"rangeNoise", m.rangeNoise},
                 {"minSigma", m.minSigma}, {"huber", m.huber},
                 {"priorTranslation", m.priorTranslation}, {"priorYaw", m.priorYaw}}},
      {"splitMerge", {{"baseTolerance", sm.baseTolerance}, {"rangeTolerance", sm.rangeTolerance},
                      {"maxGap", sm.maxGap}, {"gapPerMetre", sm.gapPerMetre},
                      {"minPoints", sm.minPoints}, {"mergeAngleDeg", sm.mergeAngleDeg},
                      {"inserts", s.inserts}}},
      {"range", {{"min", s.minRange}, {"max", s.maxRange}, {"cloudMax", s.cloudMaxRange}}}};
  return writeText(outDir + "/report.json", j.dump(2));
}

}  // namespace traverse::slam::rover::internal
