#pragma once
// Seeds for independent, reproducible random streams (one per sweep, per sensor, ...).
#include <cstdint>

namespace traverse::sim {

// SplitMix64 of (seed, stream): well-spread seeds for std::mt19937_64.
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + stream + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace traverse::sim
