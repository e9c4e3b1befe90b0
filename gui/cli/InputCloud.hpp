#pragma once
// The cloud a command works on: a cloud file (any format readCloudFile reads) or a SLAM
// result folder, whose cloud.ply is read.
#include <string>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse::cli {

// `purpose` words the error for a cloud without points ("PATH holds no points to find planes
// in" for "to find planes in"); an empty `purpose` returns such a cloud as it is.
Result<PointCloud> readInputCloud(const std::string& fileOrSlamFolder, const std::string& purpose,
                                  const Progress& progress);

}  // namespace traverse::cli
