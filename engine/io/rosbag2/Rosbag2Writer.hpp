#pragma once
// Writes a ROS 2 bag folder with the sqlite3 storage, as `ros2 bag record -s sqlite3` does:
// FOLDER/FOLDER_0.db3 (tables topics and messages, an index on timestamp) and
// FOLDER/metadata.yaml (version 5, every topic with its message count). Messages are CDR
// bytes (CdrWriter.hpp). The database is filled in one transaction and metadata.yaml is
// written last, so a folder without it is an unfinished bag. Not thread-safe.
#include <cstdint>
#include <memory>
#include <string>

#include "core/Result.hpp"

namespace traverse::rosbag2 {

class Rosbag2Writer {
 public:
  static Result<Rosbag2Writer> open(const std::string& folder);
  Rosbag2Writer(Rosbag2Writer&&) noexcept;
  Rosbag2Writer& operator=(Rosbag2Writer&&) noexcept;
  ~Rosbag2Writer();

  // type in ROS 2 spelling ("sensor_msgs/msg/Imu"); returns the topic id.
  Result<std::int64_t> addTopic(const std::string& name, const std::string& type);
  Status write(std::int64_t topic, std::int64_t timestampNs, const std::uint8_t* data,
               std::size_t size);
  Status close();

  struct Impl;

 private:
  explicit Rosbag2Writer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::rosbag2
