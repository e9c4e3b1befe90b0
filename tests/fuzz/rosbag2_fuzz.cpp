// Fuzz target: the bytes are one CDR message; the first byte after the encapsulation
// header is not special, every decoder is tried on every input (the seeds are valid for one
// of them each). A second path writes the bytes as a .db3 file and opens it as a bag, so
// that the sqlite-facing code sees damaged databases too (only for inputs that still start
// with the sqlite magic, to keep the replay fast).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "io/rosbag2/CdrMessages.hpp"
#include "io/rosbag2/Rosbag2Reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace traverse::rosbag2;
  (void)decodeVelodyneScan(data, size);
  (void)decodePointCloud2(data, size);
  (void)decodeLaserScan(data, size);
  (void)decodeImu(data, size);
  if (size > 16 && std::memcmp(data, "SQLite format 3", 15) == 0) {
    // One file per process: two fuzz runs (or replays) at once must not share it.
    static const auto path = std::filesystem::temp_directory_path() /
                             ("traverse_rosbag2_fuzz." + std::to_string(::getpid()) + ".db3");
    {
      std::ofstream f(path, std::ios::binary);
      f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    auto bag = Rosbag2Reader::open(path.string());
    if (bag.ok()) {
      (void)bag->forEachMessage({}, [](const BagMessage& m) {
        (void)decodeVelodyneScan(m.data.data(), m.data.size());
        return traverse::Status();
      });
    }
    std::filesystem::remove(path);
  }
  return 0;
}
