#include "SlamResult.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include "io/cloud/CloudFile.hpp"

namespace traverse::gui {
namespace {

const QString kPoseTree = QStringLiteral("posetree.json");

std::string str(const QString& s) { return s.toStdString(); }

Result<QJsonObject> readJsonObject(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return Error::io(str(path) + ": cannot be opened");
  QJsonParseError error{};
  const QJsonDocument doc = QJsonDocument::fromJson(file.readAll(), &error);
  if (error.error != QJsonParseError::NoError) {
    return Error::format(str(path) + ": not valid JSON at byte " +
                         std::to_string(error.offset) + " (" + str(error.errorString()) + ")");
  }
  if (!doc.isObject()) return Error::format(str(path) + ": the top level is not a JSON object");
  return doc.object();
}

Eigen::Vector3d vector3(const QJsonValue& value) {
  const QJsonArray a = value.toArray();
  if (a.size() != 3) return Eigen::Vector3d::Constant(std::nan(""));
  return {a[0].toDouble(), a[1].toDouble(), a[2].toDouble()};
}

// "images": {"front": {...}, "back": {...}}; [] or {} when the profile has no cameras.
std::vector<PoseImage> readImages(const QJsonValue& value, const QDir& folder) {
  std::vector<PoseImage> images;
  const QJsonObject object = value.toObject();
  for (auto it = object.begin(); it != object.end(); ++it) {
    const QJsonObject o = it.value().toObject();
    PoseImage image;
    image.camera = it.key();
    image.topic = o.value(QStringLiteral("topic")).toString();
    image.stamp = o.value(QStringLiteral("stamp")).toDouble();
    const QString file = o.value(QStringLiteral("file")).toString();
    image.file = file.isEmpty() ? QString() : folder.absoluteFilePath(file);
    image.score = o.value(QStringLiteral("score")).toDouble();
    image.candidates = o.value(QStringLiteral("candidates")).toArray().size();
    images.push_back(image);
  }
  // Front before back, whatever the JSON's key order.
  std::stable_sort(images.begin(), images.end(), [](const PoseImage& a, const PoseImage& b) {
    return (a.camera == QLatin1String("front")) > (b.camera == QLatin1String("front"));
  });
  return images;
}

Result<PoseNode> readNode(const QJsonObject& o, int index, const QString& path,
                          const QDir& folder) {
  PoseNode node;
  const QJsonObject points = o.value(QStringLiteral("points")).toObject();
  if (!o.contains(QStringLiteral("id")) || !points.contains(QStringLiteral("first")) ||
      !points.contains(QStringLiteral("count"))) {
    return Error::format(str(path) + ": keyframe " + std::to_string(index) +
                         " lacks its id or its points {first, count}");
  }
  node.id = static_cast<std::uint32_t>(o.value(QStringLiteral("id")).toDouble());
  node.time = o.value(QStringLiteral("time")).toDouble();
  node.position = vector3(o.value(QStringLiteral("position")));
  const QJsonArray q = o.value(QStringLiteral("rotation")).toArray();
  if (q.size() == 4) {
    node.rotation = Eigen::Quaterniond(q[3].toDouble(), q[0].toDouble(), q[1].toDouble(),
                                       q[2].toDouble());
  }
  const double first = points.value(QStringLiteral("first")).toDouble(-1);
  const double count = points.value(QStringLiteral("count")).toDouble(-1);
  if (first < 0 || count < 0) {
    return Error::format(str(path) + ": keyframe " + std::to_string(node.id) +
                         " has a negative point range");
  }
  node.firstPoint = static_cast<std::size_t>(first);
  node.pointCount = static_cast<std::size_t>(count);
  node.images = readImages(o.value(QStringLiteral("images")), folder);
  return node;
}

Result<std::vector<PoseNode>> readPoseTree(const QString& path, const QDir& folder) {
  auto root = readJsonObject(path);
  if (!root) return root.error();
  const QJsonValue keyframes = root->value(QStringLiteral("keyframes"));
  if (!keyframes.isArray()) {
    return Error::format(str(path) + ": has no \"keyframes\" array");
  }
  std::vector<PoseNode> nodes;
  int index = 0;
  for (const QJsonValue& value : keyframes.toArray()) {
    auto node = readNode(value.toObject(), index++, path, folder);
    if (!node) return node.error();
    nodes.push_back(std::move(*node));
  }
  return nodes;
}

Status checkRanges(const std::vector<PoseNode>& nodes, std::size_t points,
                   const QString& treePath) {
  for (const PoseNode& n : nodes) {
    if (n.firstPoint + n.pointCount > points) {
      return Error::format(str(treePath) + ": keyframe " + std::to_string(n.id) +
                           "'s points end at " + std::to_string(n.firstPoint + n.pointCount) +
                           ", past the " + std::to_string(points) + " points of cloud.ply");
    }
  }
  return {};
}

void readReport(const QDir& folder, SlamResultData& data) {
  const QString path = folder.filePath(QStringLiteral("report.json"));
  if (!QFileInfo::exists(path)) return;
  auto report = readJsonObject(path);
  if (!report) {
    data.warnings << QString::fromStdString(report.error().message);
    return;
  }
  const QString name = report->value(QStringLiteral("processName")).toString();
  if (!name.isEmpty()) data.name = name;
  const QJsonObject recording = report->value(QStringLiteral("recording")).toObject();
  if (recording.contains(QStringLiteral("start"))) {
    data.recordingStart = recording.value(QStringLiteral("start")).toDouble();
  }
}

}  // namespace

bool isSlamResult(const QString& path) {
  const QFileInfo info(path);
  if (info.isDir()) return QFileInfo::exists(QDir(path).filePath(kPoseTree));
  return info.isFile() && info.fileName() == kPoseTree;
}

QString slamResultFolder(const QString& path) {
  const QFileInfo info(path);
  return info.isDir() ? info.absoluteFilePath() : info.absolutePath();
}

Result<SlamResultData> readSlamResult(const QString& path, const Progress& progress) {
  SlamResultData data;
  data.folder = slamResultFolder(path);
  const QDir folder(data.folder);
  data.name = folder.dirName();
  const QString treePath = folder.filePath(kPoseTree);
  if (!QFileInfo::exists(treePath)) {
    return Error::io(str(data.folder) + ": holds no posetree.json, so it is not a SLAM result");
  }
  auto nodes = readPoseTree(treePath, folder);
  if (!nodes) return nodes.error();
  data.nodes = std::move(*nodes);
  progress.report(0.02, "reading cloud.ply");
  auto cloud = readCloudFile(str(folder.filePath(QStringLiteral("cloud.ply"))),
                             progress.child(0.02, 0.95));
  if (!cloud) return cloud.error();
  data.cloud = std::move(*cloud);
  TRAVERSE_TRY(checkRanges(data.nodes, data.cloud.size(), treePath));
  const QString tum = folder.filePath(QStringLiteral("trajectory.tum"));
  if (QFileInfo::exists(tum)) {
    auto trajectory = readTum(str(tum));
    if (trajectory) {
      data.trajectory = std::move(*trajectory);
    } else {
      data.warnings << QString::fromStdString(trajectory.error().message);
    }
  } else {
    data.warnings << QStringLiteral("trajectory.tum is missing, so no trajectory is drawn");
  }
  data.recordingStart = data.nodes.empty() ? 0.0 : data.nodes.front().time;
  readReport(folder, data);
  progress.report(1.0, "done");
  return data;
}

}  // namespace traverse::gui
