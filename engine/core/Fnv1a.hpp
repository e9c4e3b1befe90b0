#pragma once
// FNV-1a, 64 bits, fed in pieces: a checksum or a cache key, not a security boundary. The
// classifier's model file checks its forest bytes with it; the tests key simulated sessions.
//
//   Fnv1a f;
//   f.add(bytes);
//   std::uint64_t h = f.value();
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace traverse {

class Fnv1a {
 public:
  void add(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      h_ ^= p[i];
      h_ *= 1099511628211ull;
    }
  }
  void add(std::string_view s) { add(s.data(), s.size()); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace traverse
