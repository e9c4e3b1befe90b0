#pragma once
// The devices of a rig, kept in the Traverse rig file (rig.json, docs/rig.md) beside the
// frames the SLAM reads: an optional "devices" object,
//   "devices": {"vlp16": "127.0.0.1:2368", "vlp16PositionPort": 8308,
//               "hokuyo": "127.0.0.1:10940", "rplidar": "/dev/ttyUSB0",
//               "rplidarMode": "scan" | "express", "pantilt": "/dev/ttyACM0",
//               "webcams": [{"source": "/dev/video0", "name": "front"}, ...]}
// every key optional. The Acquire dock loads and saves it (Load Rig… / Save Rig…).
// Pure file I/O; errors are one sentence naming the file.
#include <string>

#include "core/Result.hpp"
#include "devices/Recorder.hpp"

namespace traverse::devices {

// The devices of `path` as recorder settings (no bag, no duration); an error for a file
// that is missing, not JSON, without a "devices" object, or with a malformed entry.
Result<RecorderSettings> readRigDevices(const std::string& path);

// `s`'s devices written as `path`'s "devices" object, atomically; the file's other keys
// (rig, frames, ...) are kept, a new file holds the devices alone. An error for an existing
// file that is not a JSON object (it is left as it was).
Status writeRigDevices(const std::string& path, const RecorderSettings& s);

}  // namespace traverse::devices
