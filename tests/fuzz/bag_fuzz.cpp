// Fuzz target: parse a bag from memory (index or scan), read every message, decode the
// sensor types we know and format the summary. Must never crash or hang on any input.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/bag/BagInfoFormat.hpp"
#include "io/bag/BagReader.hpp"
#include "io/messages/RosSerialization.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace traverse;
  auto reader = BagReader::openMemory(std::vector<std::uint8_t>(data, data + size), "fuzz.bag");
  if (!reader.ok()) return 0;
  (void)formatBagInfo(reader->info());
  (void)reader->read({}, [](const BagMessageView& m) {
    const std::string& type = m.connection->type;
    if (type == "sensor_msgs/Imu") (void)ros::decode<msg::Imu>(m.data, m.size);
    if (type == "sensor_msgs/LaserScan") (void)ros::decode<msg::LaserScan>(m.data, m.size);
    if (type == "sensor_msgs/PointCloud2") (void)ros::decode<msg::PointCloud2>(m.data, m.size);
    if (type == "tf2_msgs/TFMessage") (void)ros::decode<msg::TFMessage>(m.data, m.size);
    (void)ros::decodeHeader(m.data, m.size);
    return Status{};
  });
  return 0;
}
