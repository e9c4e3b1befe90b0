#pragma once
// The `traverse info` text for a ROS 2 bag, laid out like `ros2 bag info` (times in UTC).
#include <string>

#include "core/Result.hpp"

namespace traverse {

Result<std::string> describeRosbag2(const std::string& path);

}  // namespace traverse
