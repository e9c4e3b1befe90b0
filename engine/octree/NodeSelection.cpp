#include "octree/NodeSelection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace traverse::octree {

Status NodeSelectionSettings::validate() const {
  if (pointBudget == 0) return Error::invalid("the point budget must be at least 1 point");
  if (!(minSpacingPixels > 0.0)) {
    return Error::invalid("the minimum spacing must be more than 0 pixels");
  }
  return Status::success();
}

NodeTree::NodeTree(std::vector<EptNode> nodes, int span)
    : nodes_(std::move(nodes)), children_(nodes_.size()), span_(std::max(1, span)) {
  const auto byKey = [](const EptNode& a, const EptNode& b) { return a.key < b.key; };
  if (!std::is_sorted(nodes_.begin(), nodes_.end(), byKey)) {
    std::stable_sort(nodes_.begin(), nodes_.end(), byKey);
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const EptKey& key = nodes_[i].key;
    auto parent = nodes_.end();
    if (key.d > 0) {
      const EptKey up = key.parent();
      parent = std::lower_bound(nodes_.begin(), nodes_.end(), up,
                                [](const EptNode& n, const EptKey& k) { return n.key < k; });
      if (parent != nodes_.end() && !(parent->key == up)) parent = nodes_.end();
    }
    if (parent == nodes_.end()) {
      roots_.push_back(i);
    } else {
      children_[static_cast<std::size_t>(parent - nodes_.begin())].push_back(i);
    }
  }
}

double projectedSize(const Bounds& cube, const ViewVolume& view) {
  const Eigen::Vector3d centre = 0.5 * (cube.min + cube.max);
  const double edge = (cube.max - cube.min).maxCoeff();
  if (view.parallel) return edge * view.pixelsPerMetre;
  const double radius = 0.5 * (cube.max - cube.min).norm();
  const double distance = (centre - view.eye).norm() - radius;
  if (distance <= 1e-9) return std::numeric_limits<double>::infinity();
  return edge / distance * view.pixelsPerRadian;
}

bool intersects(const Bounds& box, const ViewVolume& view) {
  for (const Eigen::Vector4d& plane : view.planes) {
    // The box corner furthest along the plane's normal: if it is outside, the box is.
    Eigen::Vector3d far;
    for (int a = 0; a < 3; ++a) far[a] = plane[a] >= 0 ? box.max[a] : box.min[a];
    if (plane.head<3>().dot(far) + plane.w() < 0) return false;
  }
  return true;
}

NodeSelection NodeTree::select(const ViewVolume& view,
                               const NodeSelectionSettings& settings) const {
  using Entry = std::pair<double, std::size_t>;  // screen size, node
  std::priority_queue<Entry> queue;              // largest first; ties: higher index first
  auto push = [&](std::size_t node) {
    if (intersects(nodes_[node].bounds, view)) {
      queue.emplace(projectedSize(nodes_[node].bounds, view), node);
    }
  };
  for (std::size_t root : roots_) push(root);
  NodeSelection selection;
  while (!queue.empty()) {
    const auto [size, node] = queue.top();
    queue.pop();
    const auto points = static_cast<std::uint64_t>(std::max<std::int64_t>(0, nodes_[node].points));
    if (selection.points + points > settings.pointBudget) break;
    selection.points += points;
    selection.nodes.push_back(node);
    if (size / span_ < settings.minSpacingPixels) continue;  // finer points would not show
    for (std::size_t child : children_[node]) push(child);
  }
  return selection;
}

}  // namespace traverse::octree
