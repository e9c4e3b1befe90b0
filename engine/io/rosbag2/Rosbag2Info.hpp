#pragma once
// The `traverse info` text for a ROS 2 bag, laid out like `ros2 bag info` (times in UTC).
#include <cstdint>
#include <string>

#include "core/Result.hpp"

namespace traverse {

Result<std::string> describeRosbag2(const std::string& path);

// The two field formats of `ros2 bag info`, shared with the MCAP description: a size in
// binary units ("12.3 MiB") and a stamp [ns since 1970] as "Dec 21 2026 01:50:54.000000000
// UTC (1797817854.000000000)".
std::string ros2InfoSize(std::uint64_t bytes);
std::string ros2InfoStamp(std::int64_t ns);

}  // namespace traverse
