#pragma once
// Point clouds recorded in a bag: every sensor_msgs/PointCloud2 message (or those of one
// topic) decoded into PointCloud, each in its own sensor frame with its header stamp.
#include <string>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse {

struct StampedCloud {
  std::string topic;
  std::string frameId;
  double stamp = 0.0;  // [s], the message header's stamp
  PointCloud cloud;
};

// `topic` empty: all PointCloud2 topics. `maxClouds` 0: no limit.
Result<std::vector<StampedCloud>> readBagClouds(const std::string& bagPath,
                                                const std::string& topic = {},
                                                std::size_t maxClouds = 0,
                                                const Progress& progress = Progress::none());

}  // namespace traverse
