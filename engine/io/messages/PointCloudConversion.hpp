#pragma once
// sensor_msgs/PointCloud2 <-> PointCloud.
//
// Reading takes x, y, z (float32 or float64; any numeric type is accepted), `intensity`
// (any numeric type), `ring` (any integer type), and per-point time as `time` (float32 or
// float64 seconds from the sweep start, velodyne driver) or `t` (uint32 nanoseconds, Ouster).
// It honours point_step, row_step, height and is_bigendian, and drops points whose x/y/z is
// not finite (the NaN placeholders of !is_dense clouds). Coordinates larger than 10 km move
// the cloud origin to the first point so float offsets keep their precision.
//
// Writing uses the velodyne driver's packed layout: x y z (float32), then intensity
// (float32), ring (uint16), time (float32) for those fields the cloud has; point_step is the
// packed size (22 bytes with all three), height 1, is_dense true, little-endian.
#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "io/messages/Messages.hpp"

namespace traverse::ros {

Result<PointCloud> toPointCloud(const msg::PointCloud2& message);

msg::PointCloud2 toPointCloud2(const PointCloud& cloud, const msg::Header& header);

}  // namespace traverse::ros
