#pragma once
// The `rosbag info` summary of a bag, laid out exactly as rosbag 1.15 prints it (dates in the
// process's local time zone, as rosbag does: run with TZ=UTC for reproducible text).
#include <string>

#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "io/bag/BagReader.hpp"

namespace traverse {

std::string formatBagInfo(const BagInfo& info);

// Opens `path` and formats its summary; warnings (a scanned bag) follow as extra lines.
Result<std::string> describeBag(const std::string& path,
                                const Progress& progress = Progress::none());

// Rewrites `in` (damaged, unindexed or cut) into a valid indexed bag `out` holding every
// readable message with its original connections, times and compression. `out` may equal
// `in`: the result goes to `out`.part first and is renamed over `out` at the end.
Status reindexBag(const std::string& in, const std::string& out,
                  const Progress& progress = Progress::none());

}  // namespace traverse
