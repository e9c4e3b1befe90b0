#pragma once
// Private: MCAP chunk compression ("" = none, "lz4" = the LZ4 frame format, "zstd") and the
// CRC-32 of the format. lz4 reuses the bag module's codec; zstd streams through libzstd into a
// buffer that never grows beyond the chunk's declared uncompressed size.
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::mcap::codec {

// The whole chunk or an error sentence; `declared` is the chunk's uncompressed_size, which
// the output must match exactly.
Result<std::vector<std::uint8_t>> decompress(const std::string& compression,
                                             const std::uint8_t* in, std::size_t size,
                                             std::uint64_t declared);

Result<std::vector<std::uint8_t>> compress(const std::string& compression,
                                           const std::uint8_t* in, std::size_t size);

}  // namespace traverse::mcap::codec
