#include "SessionImu.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <vector>

#include "io/bag/BagReader.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::test {

Status addSessionImu(const std::string& recording, const std::string& sessionBag, double offset,
                     const std::string& out) {
  auto writer = BagWriter::open(out);
  if (!writer) return writer.error();
  const auto& scanInfo = ros::typeInfo<msg::VelodyneScan>();
  const auto& imuInfo = ros::typeInfo<msg::Imu>();
  const auto scans = writer->addConnection("/velodyne_packets", scanInfo.type, scanInfo.md5sum,
                                           scanInfo.definition);
  const auto imu = writer->addConnection("/imu", imuInfo.type, imuInfo.md5sum, imuInfo.definition);
  struct Item {
    double time;
    std::uint32_t conn;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Item> items;
  auto live = BagReader::open(recording);
  if (!live) return live.error();
  BagQuery q;
  q.topics = {"/velodyne_packets"};
  TRAVERSE_TRY(live->read(q, [&](const BagMessageView& m) -> Status {
    items.push_back({m.time.toSec(), scans, std::vector<std::uint8_t>(m.data, m.data + m.size)});
    return {};
  }));
  auto sim = BagReader::open(sessionBag);
  if (!sim) return sim.error();
  q.topics = {"/imu"};
  TRAVERSE_TRY(sim->read(q, [&](const BagMessageView& m) -> Status {
    auto i = ros::decode<msg::Imu>(m.data, m.size);
    if (!i) return i.error();
    i->header.stamp = msg::Time::fromSec(i->header.stamp.toSec() + offset);
    items.push_back({m.time.toSec() + offset, imu, ros::encode(*i)});
    return {};
  }));
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.time < b.time; });
  for (const auto& i : items)
    TRAVERSE_TRY(writer->write(i.conn, msg::Time::fromSec(i.time), i.bytes));
  return writer->close();
}

Status replaceLaserScans(const std::string& sessionBag, const std::string& topic,
                         const std::vector<msg::LaserScan>& scans, const std::string& out) {
  auto writer = BagWriter::open(out);
  if (!writer) return writer.error();
  auto sim = BagReader::open(sessionBag);
  if (!sim) return sim.error();
  struct Item {
    double time;
    std::uint32_t conn;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Item> items;
  std::map<std::uint32_t, std::uint32_t> conns;  // the session's connection id -> out's
  std::optional<std::uint32_t> scanConn;
  TRAVERSE_TRY(sim->read(BagQuery{}, [&](const BagMessageView& m) -> Status {
    const auto& c = *m.connection;
    if (c.topic == topic) {
      if (!scanConn) scanConn = writer->addConnection(c.topic, c.type, c.md5sum, c.messageDefinition, c.callerid);
      return {};
    }
    auto it = conns.find(c.id);
    if (it == conns.end()) {
      it = conns.emplace(c.id, writer->addConnection(c.topic, c.type, c.md5sum, c.messageDefinition,
                                                     c.callerid, c.latching)).first;
    }
    items.push_back({m.time.toSec(), it->second, std::vector<std::uint8_t>(m.data, m.data + m.size)});
    return {};
  }));
  if (!scanConn) return Error::invalid(sessionBag + " has no " + topic);
  for (const auto& s : scans) items.push_back({s.header.stamp.toSec() + s.scanTime, *scanConn, ros::encode(s)});
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.time < b.time; });
  for (const auto& i : items)
    TRAVERSE_TRY(writer->write(i.conn, msg::Time::fromSec(i.time), i.bytes));
  return writer->close();
}

Result<ScanStamps> scanStamps(const std::string& path) {
  auto bag = BagReader::open(path);
  if (!bag) return bag.error();
  ScanStamps out;
  out.bagStart = bag->info().start.toSec();
  BagQuery q;
  q.topics = {"/velodyne_packets"};
  TRAVERSE_TRY(bag->read(q, [&](const BagMessageView& m) -> Status {
    auto scan = ros::decode<msg::VelodyneScan>(m.data, m.size);
    if (!scan) return scan.error();
    if (!scan->packets.empty()) out.firstPacket.push_back(scan->packets[0].stamp.toSec());
    return {};
  }));
  return out;
}

}  // namespace traverse::test
