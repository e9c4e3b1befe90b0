// Command-line helper for the python3-rosbag interop tests (driven by interop_driver.py):
//   write OUT none|bz2|lz4   record 3 s of several sensor topics (and /tf_static) with BagWriter
//   dump BAG                 JSON: topics (type, md5, count) and every message's stamp + crc32
//   info BAG                 formatBagInfo (run under TZ=UTC for stable dates)
//   reindex IN OUT           reindexBag
//   tf BAG                   JSON: every transform of /tf_static, decoded
//   types                    JSON: ROS type name, md5sum and definition per Messages.hpp type
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "io/bag/BagInfoFormat.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"

using namespace traverse;

namespace {

std::string jsonString(const std::string& s) {
  std::ostringstream o;
  o << '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') o << '\\' << c;
    else if (c < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); o << b; }
    else o << c;
  }
  o << '"';
  return o.str();
}

template <class M>
std::uint32_t add(BagWriter& w, const std::string& topic) {
  const auto& t = ros::typeInfo<M>();
  return w.addConnection(topic, t.type, t.md5sum, t.definition, "/traverse_interop");
}

int write(const std::string& out, const std::string& compression) {
  BagWriterOptions o;
  o.compression = compression == "bz2"   ? BagCompression::Bz2
                  : compression == "lz4" ? BagCompression::Lz4
                                         : BagCompression::None;
  auto w = BagWriter::open(out, o);
  if (!w.ok()) { std::cerr << w.error().message << "\n"; return 1; }
  const auto pts = add<msg::PointCloud2>(*w, "/points");
  const auto imu = add<msg::Imu>(*w, "/imu");
  const auto img = add<msg::Image>(*w, "/camera/image_raw");
  const auto scan = add<msg::LaserScan>(*w, "/scan");
  const auto odom = add<msg::Odometry>(*w, "/odom");
  const auto velo = add<msg::VelodyneScan>(*w, "/velodyne_packets");
  const auto& tfType = ros::typeInfo<msg::TFMessage>();
  const auto tf = w->addConnection("/tf_static", tfType.type, tfType.md5sum, tfType.definition,
                                   "/traverse_interop", true);
  const std::uint64_t t0 = 1650000000ull * 1000000000ull + 123456789ull;
  {  // latched once at the start, as a static_transform_publisher does
    const msg::Time t = msg::Time::fromNsec(t0);
    msg::TFMessage m;
    m.transforms.push_back({{0, t, "base_link"}, "laser_vertical",
                            {{0.1, 0.0, -0.05}, {0.0, -0.70710678118654752, 0.0,
                                                 0.70710678118654752}}});
    m.transforms.push_back({{0, t, "base_link"}, "laser_horizontal", {}});
    Status s = w->write(tf, t, ros::encode(m));
    if (!s.ok()) { std::cerr << s.error().message << "\n"; return 1; }
  }
  for (int tick = 0; tick < 300; ++tick) {  // 3 s in 10 ms ticks
    const msg::Time t = msg::Time::fromNsec(t0 + tick * 10'000'000ull);
    const msg::Header h{static_cast<std::uint32_t>(tick), t, "base_link"};
    msg::Imu m;
    m.header = h;
    m.linearAcceleration = {0.1 * std::sin(tick * 0.1), 0.2, -9.81};
    Status s = w->write(imu, t, ros::encode(m));
    if (tick % 2 == 0) {
      msg::Odometry od;
      od.header = h;
      od.childFrameId = "base_link";
      od.position = {tick * 0.01, 0, 0};
      if (s.ok()) s = w->write(odom, t, ros::encode(od));
    }
    if (tick % 5 == 0) {
      msg::LaserScan ls;
      ls.header = h;
      ls.angleMin = -2.4f; ls.angleMax = 2.4f; ls.angleIncrement = 0.00175f;
      ls.rangeMin = 0.05f; ls.rangeMax = 40.f;
      for (int i = 0; i < 500; ++i) ls.ranges.push_back(1.0f + 0.01f * ((i + tick) % 300));
      if (s.ok()) s = w->write(scan, t, ros::encode(ls));
    }
    if (tick % 10 == 0) {
      PointCloud c;
      c.setFields(kIntensity | kRing | kTime);
      for (int i = 0; i < 2000; ++i) {
        const float a = 0.00314f * i;
        c.positions.emplace_back(5 * std::cos(a), 5 * std::sin(a), 0.1f * (i % 16));
        c.intensity.push_back(static_cast<float>(i % 100));
        c.ring.push_back(static_cast<std::uint16_t>(i % 16));
        c.time.push_back(i * 5e-5f);
      }
      if (s.ok()) s = w->write(pts, t, ros::encode(ros::toPointCloud2(c, h)));
      msg::VelodyneScan vs;
      vs.header = h;
      vs.packets.resize(10);
      for (auto& p : vs.packets) { p.stamp = t; p.data.fill(static_cast<std::uint8_t>(tick)); }
      if (s.ok()) s = w->write(velo, t, ros::encode(vs));
    }
    if (tick % 20 == 0) {
      msg::Image im{h, 48, 64, "mono8", 0, 64, std::vector<std::uint8_t>(48 * 64, 7)};
      if (s.ok()) s = w->write(img, t, ros::encode(im));
    }
    if (!s.ok()) { std::cerr << s.error().message << "\n"; return 1; }
  }
  Status s = w->close();
  if (!s.ok()) { std::cerr << s.error().message << "\n"; return 1; }
  return 0;
}

int dump(const std::string& path) {
  auto r = BagReader::open(path);
  if (!r.ok()) { std::cerr << r.error().message << "\n"; return 1; }
  std::cout << "{\"topics\": {";
  bool first = true;
  for (const auto& t : r->info().topics) {
    std::string md5;
    for (const auto& c : r->connections()) if (c.topic == t.topic) md5 = c.md5sum;
    std::cout << (first ? "" : ", ") << jsonString(t.topic) << ": {\"type\": " << jsonString(t.type)
              << ", \"md5\": " << jsonString(md5) << ", \"count\": " << t.messages << "}";
    first = false;
  }
  std::cout << "}, \"messages\": [";
  first = true;
  Status s = r->read({}, [&](const BagMessageView& m) {
    const auto crc = crc32(0L, m.data, static_cast<uInt>(m.size));
    std::cout << (first ? "" : ", ") << "[" << jsonString(m.connection->topic) << ", " << m.time.sec
              << ", " << m.time.nsec << ", " << m.size << ", " << crc << "]";
    first = false;
    return Status{};
  });
  std::cout << "]}\n";
  if (!s.ok()) { std::cerr << s.error().message << "\n"; return 1; }
  return 0;
}

int tf(const std::string& path) {
  auto r = BagReader::open(path);
  if (!r.ok()) { std::cerr << r.error().message << "\n"; return 1; }
  std::cout << "[";
  bool first = true;
  BagQuery q;
  q.topics = {"/tf_static"};
  Status s = r->read(q, [&](const BagMessageView& m) -> Status {
    auto decoded = ros::decode<msg::TFMessage>(m.data, m.size);
    if (!decoded) return decoded.error();
    for (const auto& t : decoded->transforms) {
      const auto& p = t.transform.translation;
      const auto& o = t.transform.rotation;
      std::cout << (first ? "" : ", ") << "[" << jsonString(t.header.frameId) << ", "
                << jsonString(t.childFrameId) << ", [" << p.x << ", " << p.y << ", " << p.z
                << "], [" << o.x << ", " << o.y << ", " << o.z << ", " << o.w << "]]";
      first = false;
    }
    return Status{};
  });
  std::cout << "]\n";
  if (!s.ok()) { std::cerr << s.error().message << "\n"; return 1; }
  return 0;
}

template <class M>
void typeJson(const char* name, bool& first) {
  const auto& t = ros::typeInfo<M>();
  std::cout << (first ? "" : ", ") << jsonString(name) << ": [" << jsonString(t.type) << ", "
            << jsonString(t.md5sum) << ", " << jsonString(t.definition) << "]";
  first = false;
}

int types() {
  bool first = true;
  std::cout << "{";
  typeJson<msg::PointCloud2>("PointCloud2", first);
  typeJson<msg::LaserScan>("LaserScan", first);
  typeJson<msg::Image>("Image", first);
  typeJson<msg::CompressedImage>("CompressedImage", first);
  typeJson<msg::Imu>("Imu", first);
  typeJson<msg::Odometry>("Odometry", first);
  typeJson<msg::VelodyneScan>("VelodyneScan", first);
  typeJson<msg::TFMessage>("TFMessage", first);
  std::cout << "}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "write" && argc == 4) return write(argv[2], argv[3]);
  if (cmd == "dump" && argc == 3) return dump(argv[2]);
  if (cmd == "types") return types();
  if (cmd == "tf" && argc == 3) return tf(argv[2]);
  if (cmd == "info" && argc == 3) {
    auto r = BagReader::open(argv[2]);
    if (!r.ok()) { std::cerr << r.error().message << "\n"; return 1; }
    std::cout << formatBagInfo(r->info()) << "\n";
    return 0;
  }
  if (cmd == "reindex" && argc == 4) {
    Status s = reindexBag(argv[2], argv[3]);
    if (!s.ok()) { std::cerr << s.error().message << "\n"; return 1; }
    return 0;
  }
  std::cerr << "usage: bag_interop_tool write|dump|info|reindex|tf|types ...\n";
  return 2;
}
