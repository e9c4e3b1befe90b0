#include "spatial/RadixSort.hpp"

#include <algorithm>
#include <array>

namespace traverse::spatial {

void radixSortBits(std::vector<std::uint64_t>& words, int lowBit, int bits) {
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  if (words.size() < 2 || bits <= 0) return;
  std::vector<std::uint64_t> scratch(words.size());
  std::vector<std::uint64_t>* from = &words;
  std::vector<std::uint64_t>* to = &scratch;
  for (int shift = lowBit; shift < lowBit + bits; shift += kDigit) {
    const int width = std::min(kDigit, lowBit + bits - shift);
    const std::uint64_t mask = (std::uint64_t{1} << width) - 1;
    std::array<std::size_t, kBuckets> count{};
    for (const std::uint64_t w : *from) ++count[(w >> shift) & mask];
    std::size_t sum = 0;
    for (auto& c : count) {
      const std::size_t here = c;
      c = sum;
      sum += here;
    }
    for (const std::uint64_t w : *from) (*to)[count[(w >> shift) & mask]++] = w;
    std::swap(from, to);
  }
  if (from != &words) words.swap(*from);
}

}  // namespace traverse::spatial
