#include "BagFixture.hpp"

#include "RoomScan.hpp"
#include "io/bag/BagWriter.hpp"
#include "io/messages/PointCloudConversion.hpp"
#include "io/messages/RosSerialization.hpp"

namespace traverse::gui::test {

Result<std::vector<PointCloud>> writeScanBag(const std::string& path, int sweeps) {
  auto writer = BagWriter::open(path);
  if (!writer.ok()) return writer.error();
  const ros::TypeInfo& type = ros::typeInfo<msg::PointCloud2>();
  const std::uint32_t connection = writer->addConnection(
      "/velodyne_points", type.type, type.md5sum, type.definition, "/velodyne_nodelet_manager");
  std::vector<PointCloud> clouds;
  const Room room;
  for (int i = 0; i < sweeps; ++i) {
    const Eigen::Vector3d position(1.5 + 0.5 * i, 2.4, 0.8);
    clouds.push_back(scanRoom(room, position, 0.05 * i, static_cast<unsigned>(17 + i)));
    msg::Header header;
    header.seq = static_cast<std::uint32_t>(i);
    header.stamp = msg::Time::fromNsec(1700000000000000000ull + 100000000ull * i);
    header.frameId = "velodyne";
    const msg::PointCloud2 message = ros::toPointCloud2(clouds.back(), header);
    TRAVERSE_TRY(writer->write(connection, header.stamp, ros::encode(message)));
  }
  TRAVERSE_TRY(writer->close());
  return clouds;
}

}  // namespace traverse::gui::test
