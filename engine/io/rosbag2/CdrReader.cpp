#include "io/rosbag2/CdrReader.hpp"

#include <cstring>

namespace traverse::rosbag2 {

namespace {
constexpr std::size_t kHeader = 4;
}

CdrReader::CdrReader(const std::uint8_t* data, std::size_t size, std::string what)
    : data_(data), size_(data ? size : 0), what_(std::move(what)) {
  if (size_ < kHeader) {
    fail("is shorter than the 4-byte CDR header");
    return;
  }
  if (data_[0] != 0x00 || data_[1] > 0x01) {
    fail("has encapsulation kind " + std::to_string(data_[0] << 8 | data_[1]) +
         ", not plain CDR (0 or 1)");
    return;
  }
  little_ = data_[1] == 0x01;
  pos_ = kHeader;
}

Status CdrReader::status() const {
  if (failed_) return Error::format(error_);
  return {};
}

void CdrReader::fail(const std::string& why) {
  if (failed_) return;
  failed_ = true;
  error_ = what_ + " " + why;
}

bool CdrReader::need(std::size_t n) {
  if (failed_) return false;
  if (size_ - pos_ < n) {
    fail("is truncated at byte " + std::to_string(pos_) + " (needs " + std::to_string(n) +
         " more bytes)");
    return false;
  }
  return true;
}

bool CdrReader::align(std::size_t n) {
  if (failed_) return false;
  const std::size_t rel = pos_ - kHeader;
  const std::size_t pad = (n - rel % n) % n;
  if (!need(pad)) return false;
  pos_ += pad;
  return true;
}

std::uint8_t CdrReader::u8() {
  if (!need(1)) return 0;
  return data_[pos_++];
}

bool CdrReader::boolean() { return u8() != 0; }

std::uint32_t CdrReader::u32() {
  if (!align(4) || !need(4)) return 0;
  const std::uint8_t* p = data_ + pos_;
  pos_ += 4;
  if (little_) return p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24;
  return static_cast<std::uint32_t>(p[0]) << 24 | p[1] << 16 | p[2] << 8 | p[3];
}

std::uint64_t CdrReader::u64() {
  if (!align(8) || !need(8)) return 0;
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    const std::uint64_t b = data_[pos_ + static_cast<std::size_t>(i)];
    v |= little_ ? b << (8 * i) : b << (8 * (7 - i));
  }
  pos_ += 8;
  return v;
}

float CdrReader::f32() {
  const std::uint32_t u = u32();
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

double CdrReader::f64() {
  const std::uint64_t u = u64();
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}

std::string CdrReader::string() {
  const std::uint32_t n = u32();
  if (failed_) return {};
  if (n == 0) return {};  // some writers emit 0 for an empty string
  if (!need(n)) return {};
  const char* p = reinterpret_cast<const char*>(data_ + pos_);
  pos_ += n;
  if (p[n - 1] != '\0') {
    fail("has a string without its terminating NUL at byte " + std::to_string(pos_ - n));
    return {};
  }
  return std::string(p, n - 1);
}

std::uint32_t CdrReader::sequenceLength(std::size_t elementSize) {
  const std::uint32_t n = u32();
  if (failed_) return 0;
  if (elementSize > 0 && static_cast<std::size_t>(n) > (size_ - pos_) / elementSize) {
    fail("declares " + std::to_string(n) + " elements at byte " + std::to_string(pos_ - 4) +
         " but only " + std::to_string(size_ - pos_) + " bytes follow");
    return 0;
  }
  return n;
}

void CdrReader::bytes(std::uint8_t* out, std::size_t n) {
  if (!need(n)) {
    std::memset(out, 0, n);
    return;
  }
  std::memcpy(out, data_ + pos_, n);
  pos_ += n;
}

std::vector<std::uint8_t> CdrReader::byteSequence() {
  const std::uint32_t n = sequenceLength(1);
  std::vector<std::uint8_t> v(n);
  if (n > 0) bytes(v.data(), n);
  return v;
}

std::vector<float> CdrReader::floatSequence() {
  const std::uint32_t n = sequenceLength(4);
  std::vector<float> v;
  v.reserve(n);
  for (std::uint32_t i = 0; i < n && !failed_; ++i) v.push_back(f32());
  return failed_ ? std::vector<float>{} : v;
}

}  // namespace traverse::rosbag2
