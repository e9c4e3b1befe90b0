#pragma once
// What kind of file a path holds, decided from its first bytes (not its name) so that a
// renamed file still opens; point-cloud formats fall back to the extension for text files.
#include <string>

namespace traverse {

enum class FileKind {
  Missing,      // no such file or folder
  RosBag1,      // "#ROSBAG V2.0"
  RosBag2,      // a rosbag2 folder (metadata.yaml; sqlite3 or mcap storage) or its .db3
  Mcap,         // an MCAP file ("\x89MCAP0\r\n")
  Pcap,         // libpcap capture (µs or ns, either byte order)
  PointCloud,   // PLY, PCD, LAS/LAZ, XYZ/CSV
  Ept,          // an Entwine Point Tile folder (ept.json inside) or its ept.json
  Unknown,
};

FileKind detectFileKind(const std::string& path);
const char* fileKindName(FileKind kind);

}  // namespace traverse
