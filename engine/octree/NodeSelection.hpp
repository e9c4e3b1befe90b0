#pragma once
// Which octree nodes a view draws within a point budget (the viewer's level of detail).
//
// Nodes are taken from the root down by decreasing screen size (the node cube's edge
// projected at its nearest distance from the eye, in pixels), only nodes whose cube meets the
// view volume, and a node only after its parent: the selection is coarse to fine and,
// because EPT stores each point once (a node adds to its ancestors' points), drawing every
// selected node shows the cloud at the density of its deepest selected nodes. A node is not
// refined when its point spacing (edge / span) already looks smaller than `minSpacingPixels`.
// Selection stops at the first node that would exceed the budget.
// Frames: world coordinates [m] throughout (node cubes as EptReader gives them).
// Cost: O(s log s) for s nodes looked at (selected ones and their children). Deterministic.
// Threading: select() is const and may run on any thread.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "octree/EptReader.hpp"

namespace traverse::octree {

struct ViewVolume {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();  // world [m]
  // A point p is inside when n.dot(p) + d >= 0 for each plane (n = xyz, d = w), world.
  std::array<Eigen::Vector4d, 6> planes{};
  bool parallel = false;
  double pixelsPerRadian = 1000.0;  // perspective: viewport height [px] / (2 tan(fov / 2))
  double pixelsPerMetre = 100.0;    // parallel projection: viewport height [px] / height [m]
};

struct NodeSelectionSettings {
  std::uint64_t pointBudget = 1000000;  // points drawn at most
  double minSpacingPixels = 1.0;        // [px] no refining below this apparent spacing
  Status validate() const;
};

struct NodeSelection {
  std::vector<std::size_t> nodes;  // indices into NodeTree::nodes(), a parent before its children
  std::uint64_t points = 0;        // the selected nodes' points
};

// The node list with parent/child links, built once per octree.
class NodeTree {
 public:
  // `nodes` sorted by key, as EptReader::nodes() gives them (sorted here otherwise).
  NodeTree(std::vector<EptNode> nodes, int span);

  const std::vector<EptNode>& nodes() const { return nodes_; }
  const std::vector<std::size_t>& children(std::size_t node) const { return children_[node]; }
  // The nodes whose parent is not listed (normally only 0-0-0-0): select() starts there.
  const std::vector<std::size_t>& roots() const { return roots_; }
  NodeSelection select(const ViewVolume& view, const NodeSelectionSettings& settings) const;

 private:
  std::vector<EptNode> nodes_;
  std::vector<std::vector<std::size_t>> children_;
  std::vector<std::size_t> roots_;  // nodes whose parent is not listed (normally 0-0-0-0)
  int span_ = 128;
};

// The cube's edge [px] seen from the view at the cube's nearest point (infinite when the eye
// is inside the cube's bounding sphere).
double projectedSize(const Bounds& cube, const ViewVolume& view);
// Whether the box meets the view volume (conservative: a box outside one plane is out).
bool intersects(const Bounds& box, const ViewVolume& view);

}  // namespace traverse::octree
