#include "io/bag/BagClouds.hpp"

#include "io/bag/BagReader.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse {

Result<std::vector<StampedCloud>> readBagClouds(const std::string& bagPath,
                                                const std::string& topic, std::size_t maxClouds,
                                                const Progress& progress) {
  auto reader = BagReader::open(bagPath, progress.child(0.0, 0.05));
  if (!reader.ok()) return reader.error();
  const std::string& type = ros::typeInfo<msg::PointCloud2>().type;
  BagQuery query;
  for (const auto& c : reader->connections()) {
    if (c.type == type && (topic.empty() || c.topic == topic)) query.topics.insert(c.topic);
  }
  if (query.topics.empty()) {
    return Error::invalid(bagPath + ": no " + type + " messages" +
                          (topic.empty() ? std::string() : " on topic " + topic));
  }
  std::vector<StampedCloud> clouds;
  std::size_t skipped = 0;
  Error stop = Error::cancelled();
  Status s = reader->read(query, [&](const BagMessageView& m) -> Status {
    if (m.connection->type != type) return {};
    auto pc2 = ros::decode<msg::PointCloud2>(m.data, m.size);
    auto cloud = pc2.ok() ? ros::toPointCloud(*pc2) : Result<PointCloud>(pc2.error());
    if (!cloud.ok()) {
      if (skipped++ == 0) {
        progress.warn(bagPath + ": a cloud on " + m.connection->topic + " at " +
                      std::to_string(m.time.toSec()) + " s is unreadable (" +
                      cloud.error().message + "); skipped.");
      }
      return {};
    }
    clouds.push_back({m.connection->topic, pc2->header.frameId, pc2->header.stamp.toSec(),
                      std::move(*cloud)});
    if (maxClouds != 0 && clouds.size() >= maxClouds) return stop;  // enough: stop early
    return {};
  }, progress.child(0.05, 1.0));
  if (!s.ok() && !(maxClouds != 0 && clouds.size() >= maxClouds &&
                   s.error().kind == ErrorKind::Cancelled)) {
    return s.error();
  }
  return clouds;
}

}  // namespace traverse
