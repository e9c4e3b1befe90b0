#pragma once
// The `traverse info` text for a Velodyne pcap capture: packets by kind, product and return
// mode, start time and duration, revolutions, a sample NMEA sentence, warnings.
#include <string>

#include "core/Result.hpp"

namespace traverse {

Result<std::string> describePcap(const std::string& path);

}  // namespace traverse
