#pragma once
// ROS1 wire serialisation (the bytes of a bag v2.0 message record) of the structs in
// Messages.hpp, plus each type's ROS name, md5sum and full message_definition exactly as
// rosbag writes them into a connection header.
//
// Encoding is ROS1's: little-endian, strings and variable arrays prefixed by a uint32
// length, fixed arrays unprefixed. decode() checks every length against the bytes left, so
// short or corrupt data gives an Error (never a crash, never an allocation larger than the
// input). Trailing bytes after a complete message are an error too (a wrong type).
// All functions are pure and thread-safe.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::ros {

struct TypeInfo {
  std::string type;        // "sensor_msgs/PointCloud2"
  std::string md5sum;      // 32 hex digits
  std::string definition;  // message_definition text with dependencies, as genpy emits it
};

// Specialised for every struct in Messages.hpp except Header, VelodynePacket, Transform and
// TransformStamped (parts of the messages that hold them).
template <class M>
const TypeInfo& typeInfo();

template <class M>
std::vector<std::uint8_t> encode(const M& message);

template <class M>
Result<M> decode(const std::uint8_t* data, std::size_t size);

template <class M>
Result<M> decode(const std::vector<std::uint8_t>& bytes) {
  return decode<M>(bytes.data(), bytes.size());
}

// std_msgs/String ("string data": a uint32 length and the bytes; Messages.hpp has no struct
// for it): the raw lines of a serial sensor in a bag.
const TypeInfo& stringTypeInfo();
std::vector<std::uint8_t> encodeString(const std::string& text);
// The text of a std_msgs/String; an error when the length is missing or runs past `size`
// (bytes after the text are an error too: a String is nothing but its text).
Result<std::string> decodeString(const std::uint8_t* data, std::size_t size);

// Reads just the std_msgs/Header at the start of a message (every stamped type starts with
// one); cheap way to get the stamp/frame without decoding the payload.
Result<msg::Header> decodeHeader(const std::uint8_t* data, std::size_t size);

}  // namespace traverse::ros
