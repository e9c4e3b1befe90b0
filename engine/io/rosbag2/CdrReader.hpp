#pragma once
// Bounds-checked reader of OMG CDR (XCDR1) as ROS 2 serialises messages: a 4-byte
// encapsulation header (0x00 0x00 big endian, 0x00 0x01 little endian, then 2 option bytes),
// then the data, each primitive aligned to min(size, 8) relative to the end of the header.
//
// Errors are sticky: after the first out-of-bounds or malformed read every later read
// returns 0/empty and status() reports the first failure, so a message decoder reads all
// fields and checks once. Not thread-safe; does not own the bytes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::rosbag2 {

class CdrReader {
 public:
  // `what` names the message in error messages ("message 3 on /velodyne_packets").
  CdrReader(const std::uint8_t* data, std::size_t size, std::string what);

  bool littleEndian() const { return little_; }
  bool failed() const { return failed_; }
  Status status() const;
  std::size_t position() const { return pos_; }  // from the start of the buffer
  std::size_t remaining() const { return failed_ ? 0 : size_ - pos_; }

  std::uint8_t u8();
  bool boolean();
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::uint32_t u32();
  std::uint64_t u64();
  float f32();
  double f64();
  std::string string();  // uint32 length including the NUL, then the bytes
  // A sequence length, checked against the bytes left for elements of `elementSize` bytes.
  std::uint32_t sequenceLength(std::size_t elementSize);
  // Copies n raw bytes (uint8[] / octet sequences).
  void bytes(std::uint8_t* out, std::size_t n);
  std::vector<std::uint8_t> byteSequence();
  std::vector<float> floatSequence();
  void fail(const std::string& why);

 private:
  bool align(std::size_t n);
  bool need(std::size_t n);
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool little_ = true;
  bool failed_ = false;
  std::string what_;
  std::string error_;
};

}  // namespace traverse::rosbag2
