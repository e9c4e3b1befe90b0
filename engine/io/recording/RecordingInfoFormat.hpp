#pragma once
// `traverse info` text of an MCAP file or a rosbag2 folder with MCAP storage: the layout of
// `ros2 bag info` (files, size, storage, duration, start, end, messages, topics with type,
// count and serialisation format) plus what MCAP adds: profile, writing library, chunks and
// their compression, and whether the summary was used or the file was scanned (with the
// warnings of a cut file).
#include <string>

#include "core/Progress.hpp"
#include "core/Result.hpp"

namespace traverse {

Result<std::string> describeMcap(const std::string& path,
                                 const Progress& progress = Progress::none());

// True for a folder whose metadata.yaml names the mcap storage, or that holds .mcap files
// and no metadata.yaml.
bool isMcapBagFolder(const std::string& path);

}  // namespace traverse
