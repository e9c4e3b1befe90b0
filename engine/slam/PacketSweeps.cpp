#include "slam/PacketSweeps.hpp"

#include <cmath>

#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"
#include "sensors/Vlp16Decoder.hpp"

namespace traverse::slam {
namespace {

std::uint32_t deviceMicros(const std::array<std::uint8_t, 1206>& d) {
  return d[1200] | d[1201] << 8 | d[1202] << 16 | static_cast<std::uint32_t>(d[1203]) << 24;
}

// [s] of each packet's first firing: the first packet's stamp plus the device clock's
// progress (wrapping at the hour), or the packets' own stamps when that clock is not usable.
std::vector<double> packetTimes(const msg::VelodyneScan& scan) {
  std::vector<double> times(scan.packets.size());
  constexpr double kHourUs = 3600e6;
  bool consistent = true;
  double previous = 0.0;
  for (std::size_t i = 0; i < scan.packets.size(); ++i) {
    double dt = static_cast<double>(deviceMicros(scan.packets[i].data)) -
                static_cast<double>(deviceMicros(scan.packets[0].data));
    if (dt < 0) dt += kHourUs;
    dt *= 1e-6;
    if (dt < previous || dt > 1.0) consistent = false;
    previous = dt;
    times[i] = dt;
  }
  const double first = scan.packets.empty() ? 0.0 : scan.packets[0].stamp.toSec();
  for (std::size_t i = 0; i < times.size(); ++i) {
    times[i] = consistent ? first + times[i] : scan.packets[i].stamp.toSec();
  }
  return times;
}

}  // namespace

bool isSweepType(const std::string& type) {
  return type == kPointCloud2Type || type == kVelodyneScanType;
}

Result<SweepMessage> packetSweep(const std::uint8_t* data, std::size_t size) {
  auto scan = ros::decode<msg::VelodyneScan>(data, size);
  if (!scan) return scan.error();
  return packetSweep(*scan);
}

Result<SweepMessage> packetSweep(const msg::VelodyneScan& scan) {
  SweepMessage out;
  out.cloud.setFields(kIntensity | kRing | kTime);
  if (scan.packets.empty()) return out;
  const auto times = packetTimes(scan);
  out.stamp = times.front();
  sensors::Vlp16DecoderConfig config;
  config.model = sensors::VelodyneModel::Vlp16;
  sensors::Vlp16Decoder decoder(config);
  out.cloud.reserve(scan.packets.size() * 384);
  for (std::size_t p = 0; p < scan.packets.size(); ++p) {
    const auto& bytes = scan.packets[p].data;
    auto returns = decoder.decodePacket(bytes.data(), bytes.size());
    if (!returns) {
      return Error::format("VelodyneScan packet " + std::to_string(p) + ": " +
                           returns.error().message);
    }
    const double offset = times[p] - out.stamp;
    for (std::size_t i = 0; i < returns->size(); ++i) {
      out.cloud.positions.push_back(returns->xyz[i]);
      out.cloud.intensity.push_back(returns->intensity[i]);
      out.cloud.ring.push_back(returns->ring[i]);
      out.cloud.time.push_back(static_cast<float>(offset + returns->timeOffset[i]));
    }
  }
  return out;
}

Result<SweepMessage> decodeSweepMessage(const RecordingMessage& m) {
  const std::string& type = m.topic ? m.topic->type : std::string();
  if (m.encoding == MessageEncoding::Ros1) {
    BagMessageView v;  // the ROS 1 path, unchanged
    BagConnection connection;
    connection.type = type;
    v.connection = &connection;
    v.data = m.data;
    v.size = m.size;
    return decodeSweepMessage(v);
  }
  if (type == kVelodyneScanType) {
    if (m.encoding == MessageEncoding::Native && m.scan) return packetSweep(*m.scan);
    auto scan = decodeVelodyneScan(m);
    if (!scan) return scan.error();
    return packetSweep(*scan);
  }
  if (type != kPointCloud2Type) {
    return Error::unsupported("a " + type + " message is no sweep (" + kPointCloud2Type +
                              " or " + kVelodyneScanType + ")");
  }
  auto decoded = decodePointCloud2(m);
  if (!decoded) return decoded.error();
  auto cloud = ros::toPointCloud(*decoded);
  if (!cloud) return cloud.error();
  SweepMessage out;
  out.stamp = decoded->header.stamp.toSec();
  out.cloud = std::move(*cloud);
  return out;
}

Result<SweepMessage> decodeSweepMessage(const BagMessageView& m) {
  const std::string type = m.connection ? m.connection->type : std::string();
  if (type == kVelodyneScanType) return packetSweep(m.data, m.size);
  if (type != kPointCloud2Type) {
    return Error::unsupported("a " + type + " message is no sweep (" + kPointCloud2Type +
                              " or " + kVelodyneScanType + ")");
  }
  auto decoded = ros::decode<msg::PointCloud2>(m.data, m.size);
  if (!decoded) return decoded.error();
  auto cloud = ros::toPointCloud(*decoded);
  if (!cloud) return cloud.error();
  SweepMessage out;
  out.stamp = decoded->header.stamp.toSec();
  out.cloud = std::move(*cloud);
  return out;
}

}  // namespace traverse::slam
