#pragma once
// Helpers shared by the cloud I/O tests: a realistic generated cloud, the independent LAS
// reader (las_reference.py run by /usr/bin/python3), and byte-level file helpers.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "TestData.hpp"  // runCommand, realData, scratchDir
#include "core/PointCloud.hpp"

namespace traverse::test {

// A scanned-room-like cloud: n points on the walls, floor and ceiling of a 12 x 8 x 3 m room
// with sensor noise, at `origin` (use a UTM-like origin to exercise large coordinates), with
// every field filled with varied values.
PointCloud makeRoomCloud(std::size_t n, const Eigen::Vector3d& origin, std::uint32_t seed = 7);

// key=value facts printed by las_reference.py for a LAS file; empty if python failed.
std::map<std::string, double> lasReference(const std::string& path);

std::vector<std::uint8_t> readBytes(const std::string& path);
void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace traverse::test
