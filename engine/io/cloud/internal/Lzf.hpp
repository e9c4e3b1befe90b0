#pragma once
// LZF decompression (the codec of PCD's binary_compressed body), written from the format
// description: a control byte < 32 starts a literal run of ctrl+1 bytes; otherwise its top
// three bits are a length (7 = read one more length byte), plus 2, and the low five bits with
// the next byte are a back-reference distance minus one.
#include <cstddef>
#include <cstdint>

namespace traverse::cloudio {

// Decompresses `in` into exactly `outSize` bytes of `out`; false when the data is corrupt
// (a reference before the start, a run past either end) or does not fill `outSize`.
bool lzfDecompress(const std::uint8_t* in, std::size_t inSize, std::uint8_t* out,
                   std::size_t outSize);

}  // namespace traverse::cloudio
