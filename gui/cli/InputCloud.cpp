#include "cli/InputCloud.hpp"

#include "io/cloud/CloudFile.hpp"

namespace traverse::cli {

Result<PointCloud> readInputCloud(const std::string& fileOrSlamFolder, const std::string& purpose,
                                  const Progress& progress) {
  auto path = cloudPathOf(fileOrSlamFolder);
  if (!path) return path.error();
  auto cloud = readCloudFile(*path, progress);
  if (!cloud) return cloud.error();
  if (cloud->empty() && !purpose.empty()) {
    return Error::format(*path + " holds no points " + purpose);
  }
  return cloud;
}

}  // namespace traverse::cli
