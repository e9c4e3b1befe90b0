#pragma once
// Private: chunk compression of bag v2.0 ("none", "bz2", "lz4" = the LZ4 frame format as
// written by ROS's roslz4). Decompression streams into a buffer that grows only as output
// is produced and never beyond the chunk header's declared size, so a corrupt size field
// cannot make us allocate more than the data really holds.
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::bag {

struct Decompressed {
  std::vector<std::uint8_t> bytes;
  bool complete = true;  // false: the stream was damaged or cut; `bytes` is the good prefix
  std::string problem;   // what went wrong when !complete
};

// `compression` is the chunk header's value; unknown names give an Unsupported error.
Result<Decompressed> decompressChunk(const std::string& compression, const std::uint8_t* in,
                                     std::size_t inSize, std::uint32_t declaredSize);

// level: bz2 block size 1..9 (ROS uses 9); lz4 uses the default fast mode.
Result<std::vector<std::uint8_t>> compressChunk(const std::string& compression,
                                                const std::uint8_t* in, std::size_t inSize);

}  // namespace traverse::bag
