#pragma once
// A SLAM Post-process result folder as the window shows it (seed 000 Figure 5): cloud.ply
// (map frame, a pose id per point), posetree.json (keyframes with pose, time, their range of
// cloud.ply and their image pair), trajectory.tum and, when present, report.json.
//
// readSlamResult() is pure and thread-safe (the window runs it off the UI thread). Times are
// ROS seconds; positions are metres in the map frame.
#include <QString>
#include <QStringList>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "core/Trajectory.hpp"

namespace traverse::gui {

// One camera's chosen frame for a keyframe ("images" of posetree.json).
struct PoseImage {
  QString camera;         // "front", "back"
  QString topic;
  double stamp = 0.0;     // [s] ROS time of the frame
  QString file;           // absolute path (posetree.json holds it relative to the folder)
  double score = 0.0;     // focus score, higher = sharper
  int candidates = 0;     // frames it was chosen among
};

struct PoseNode {
  std::uint32_t id = 0;
  double time = 0.0;  // [s] ROS time of the keyframe's sweep
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  std::size_t firstPoint = 0, pointCount = 0;  // its points in cloud.ply
  std::vector<PoseImage> images;               // empty: no images for this pose
};

struct SlamResultData {
  QString folder;           // absolute
  QString name;             // report.json's process name, else the folder's name
  double recordingStart = 0.0;  // [s] ROS time times are shown from (report, else 1st pose)
  PointCloud cloud;
  std::vector<PoseNode> nodes;
  Trajectory trajectory;
  QStringList warnings;     // e.g. "trajectory.tum is missing"
};

// A folder holding posetree.json, or a file named posetree.json.
bool isSlamResult(const QString& path);
// The folder of such a path.
QString slamResultFolder(const QString& path);

// Reads the folder `path` (or the folder of its posetree.json). Errors are one sentence naming
// the file: a missing or malformed posetree.json, an unreadable cloud.ply, point ranges beyond
// the cloud.
Result<SlamResultData> readSlamResult(const QString& path,
                                      const Progress& progress = Progress::none());

}  // namespace traverse::gui
