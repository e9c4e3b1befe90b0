#pragma once
// A stable LSD radix sort of 64-bit words by a bit field of theirs: bits [lowBit, lowBit +
// bits). Grids pack (cell key << 32 | point index) in one word and sort by the key only, so
// the points of a cell come out in index order. O(n) per 11-bit digit, one scratch buffer.
#include <cstdint>
#include <vector>

namespace traverse::spatial {

void radixSortBits(std::vector<std::uint64_t>& words, int lowBit, int bits);

}  // namespace traverse::spatial
