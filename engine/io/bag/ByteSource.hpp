#pragma once
// Private: random-access bytes of a bag, from a file (pread, thread-safe) or from memory.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::bag {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  // Reads exactly n bytes at pos; false when the range is outside the source or I/O fails.
  virtual bool read(std::uint64_t pos, void* dst, std::size_t n) const = 0;
  // Direct pointer for memory sources (nullptr for files).
  virtual const std::uint8_t* data() const { return nullptr; }
};

Result<std::shared_ptr<ByteSource>> openFileSource(const std::string& path);
std::shared_ptr<ByteSource> memorySource(std::vector<std::uint8_t> bytes);
// Non-owning view; the caller keeps the bytes alive while the source is used.
std::shared_ptr<ByteSource> memoryView(const std::uint8_t* data, std::size_t size);

}  // namespace traverse::bag
