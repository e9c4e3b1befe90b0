#pragma once
// planes.json, what `traverse planes --out` and the window's Planes dock write: {"points",
// "assigned", "threshold", "min_area", "hull_kind": "cells", "planes": [{"id", "class",
// "normal", "d", "centroid", "inliers", "rms", "area", "width", "height", "hull"}]} in the
// cloud's world frame (`origin` added to the engine's offsets), metres.
#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "segment/Planes.hpp"

namespace traverse::segment {

// The JSON text (ends in a newline). `points`: the cloud's size.
std::string planesJson(const PlaneResult& result, const Eigen::Vector3d& origin, std::size_t points,
                       const PlaneSettings& settings);

}  // namespace traverse::segment
