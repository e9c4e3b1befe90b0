// CloudView's picking: the click's ray from VTK's display-to-world transform, then the cloud
// points near that ray (a cone of the pixel tolerance in perspective, a cylinder in parallel
// projection); the nearest surface wins, and on it the point closest to the ray.
#include <vtkCamera.h>

#include <cmath>
#include <limits>
#include <memory>

#include "CloudViewImpl.hpp"

namespace traverse::gui {
namespace {

struct Ray {
  Eigen::Vector3d origin;     // VTK coordinates: the eye (perspective) or the near plane
  Eigen::Vector3d direction;  // unit
  double radiusPerMetre = 0;  // perspective: tolerance radius per metre along the ray
  double radius = 0;          // parallel: tolerance radius [m]
  double toleranceAt(double t) const { return radius + radiusPerMetre * t; }
};

Eigen::Vector3d displayToWorld(vtkRenderer* renderer, double x, double y, double z) {
  renderer->SetDisplayPoint(x, y, z);
  renderer->DisplayToWorld();
  double w[4];
  renderer->GetWorldPoint(w);
  const double h = std::abs(w[3]) > 1e-300 ? w[3] : 1.0;
  return {w[0] / h, w[1] / h, w[2] / h};
}

struct Candidate {
  double t = 0, offPixels = 0;
  int layer = -1;
  const PointCloud* cloud = nullptr;  // the layer's cloud or an indexed layer's tile
  std::size_t index = 0;
  double offMetres = 0;
};

// The points of `cloud` within the ray's tolerance; `base` = cloud origin - scene origin -
// ray origin (a point in the ray's frame is p + base).
void addCandidates(const PointCloud& cloud, const Eigen::Vector3d& base, const Ray& ray,
                   double clipZ, int layer, std::vector<Candidate>& candidates) {
  const auto& positions = cloud.positions;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d q = positions[i].cast<double>() + base;
    const double t = q.dot(ray.direction);
    if (t <= 0) continue;
    const double tol = ray.toleranceAt(t);
    const double off2 = q.squaredNorm() - t * t;
    if (off2 > tol * tol) continue;
    if (q.z() + ray.origin.z() > clipZ) continue;
    const double off = std::sqrt(std::max(0.0, off2));
    candidates.push_back({t, off / tol, layer, &cloud, i, off});
  }
}

// Whether a cube (VTK coordinates) may hold points within the ray's tolerance: its bounding
// sphere against the cone.
bool cubeMeetsRay(const Bounds& cube, const Ray& ray) {
  const Eigen::Vector3d q = 0.5 * (cube.min + cube.max) - ray.origin;
  const double radius = 0.5 * (cube.max - cube.min).norm();
  const double t = q.dot(ray.direction);
  if (t + radius <= 0) return false;
  const double off = std::sqrt(std::max(0.0, q.squaredNorm() - t * t));
  return off <= radius + ray.toleranceAt(std::max(0.0, t + radius));
}

}  // namespace

std::optional<CloudPick> CloudView::pick(const QPoint& pos, double pixelTolerance) const {
  vtkRenderer* renderer = impl_->renderer;
  const int* size = impl_->window->GetSize();
  if (size[0] <= 0 || size[1] <= 0 || impl_->layers.empty()) return std::nullopt;
  const double ratio = impl_->widget->devicePixelRatioF();
  const double dx = pos.x() * ratio, dy = size[1] - 1 - pos.y() * ratio;
  const Eigen::Vector3d nearPoint = displayToWorld(renderer, dx, dy, 0.0);
  const Eigen::Vector3d farPoint = displayToWorld(renderer, dx, dy, 1.0);
  vtkCamera* camera = renderer->GetActiveCamera();
  Ray ray;
  ray.direction = (farPoint - nearPoint).normalized();
  const double metresPerPixelTan =
      2.0 * std::tan(camera->GetViewAngle() * M_PI / 360.0) / size[1];
  if (camera->GetParallelProjection()) {
    ray.origin = nearPoint;
    ray.radius = 2.0 * camera->GetParallelScale() / size[1] * pixelTolerance * ratio;
  } else {
    double eye[3];
    camera->GetPosition(eye);
    ray.origin = {eye[0], eye[1], eye[2]};
    ray.radiusPerMetre = metresPerPixelTan * pixelTolerance * ratio;
  }
  const double clipZ = impl_->clipAbove ? *impl_->clipAbove - impl_->sceneOrigin.z()
                                        : std::numeric_limits<double>::infinity();
  std::vector<Candidate> candidates;
  std::vector<std::shared_ptr<const PointCloud>> tiles;  // keeps the tiles read for the pick
  for (std::size_t l = 0; l < impl_->layers.size(); ++l) {
    const auto& layer = impl_->layers[l];
    if (!layer.visible) continue;
    if (!layer.octree) {
      addCandidates(*layer.cloud, layer.shift - ray.origin, ray, clipZ, static_cast<int>(l),
                    candidates);
      continue;
    }
    // Every node near the ray, at every depth: the cloud at full resolution there.
    const Eigen::Vector3d origin = impl_->sceneOrigin;
    for (auto& tile : layer.octree->tilesWhere([&](const Bounds& world) {
           Bounds cube;
           cube.min = world.min - origin;
           cube.max = world.max - origin;
           return cubeMeetsRay(cube, ray);
         })) {
      addCandidates(*tile, tile->origin - origin - ray.origin, ray, clipZ, static_cast<int>(l),
                    candidates);
      tiles.push_back(std::move(tile));
    }
  }
  // The front-most point in the innermost ring that holds any: what the cursor is on. (The
  // front-most point of the whole cone would sit at its rim on a surface seen at an angle.)
  const Candidate* best = nullptr;
  for (double ring : {0.25, 0.5, 1.0}) {
    for (const Candidate& c : candidates) {
      if (c.offPixels <= ring && (best == nullptr || c.t < best->t)) best = &c;
    }
    if (best != nullptr) break;
  }
  if (best == nullptr) return std::nullopt;
  CloudPick result;
  result.layer = best->layer;
  result.index = best->index;
  result.world = best->cloud->world(best->index);
  result.rayDistance = best->offMetres;
  return result;
}

std::optional<QPointF> CloudView::worldToWidget(const Eigen::Vector3d& world) const {
  vtkRenderer* renderer = impl_->renderer;
  const int* size = impl_->window->GetSize();
  if (size[0] <= 0 || size[1] <= 0) return std::nullopt;
  const Eigen::Vector3d v = world - impl_->sceneOrigin;
  renderer->SetWorldPoint(v.x(), v.y(), v.z(), 1.0);
  renderer->WorldToDisplay();
  double d[3];
  renderer->GetDisplayPoint(d);
  if (d[2] < 0.0 || d[2] > 1.0) return std::nullopt;  // behind the eye or past the far plane
  const double ratio = impl_->widget->devicePixelRatioF();
  return QPointF(d[0] / ratio, (size[1] - 1 - d[1]) / ratio);
}

}  // namespace traverse::gui
