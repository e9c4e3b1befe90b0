#pragma once
// The LAS public header block (1.2 / 1.3 / 1.4) as read and written here, and the point
// record layouts of point formats 0-10 (ASPRS LAS 1.4 R15). Little-endian on disk.
#include <array>
#include <cstdint>
#include <string>

namespace traverse::cloudio {

struct LasHeader {
  std::uint16_t fileSourceId = 0;
  std::uint16_t globalEncoding = 0;
  std::uint8_t versionMajor = 1, versionMinor = 2;
  std::string systemId, software;  // 32 chars each on disk
  std::uint16_t creationDay = 0, creationYear = 0;
  std::uint16_t headerSize = 227;
  std::uint32_t pointOffset = 227;
  std::uint32_t vlrCount = 0;
  std::uint8_t pointFormat = 3;  // with bits 6/7 (LAZ) kept as read
  std::uint16_t recordLength = 34;
  std::uint32_t legacyCount = 0;
  std::array<std::uint32_t, 5> legacyByReturn{};
  std::array<double, 3> scale{0.001, 0.001, 0.001};
  std::array<double, 3> offset{0, 0, 0};
  std::array<double, 3> max{0, 0, 0}, min{0, 0, 0};
  std::uint64_t waveformStart = 0;  // 1.3+
  std::uint64_t evlrStart = 0;      // 1.4
  std::uint32_t evlrCount = 0;      // 1.4
  std::uint64_t count = 0;          // 1.4: 64-bit count (else legacyCount)
  std::array<std::uint64_t, 15> byReturn{};

  // The header's fixed size for the version (227, 235, 375).
  static std::uint16_t sizeFor(int minor) { return minor >= 4 ? 375 : minor == 3 ? 235 : 227; }
};

// Minimum record length of point format 0-10; 0 if unknown.
inline std::uint16_t lasRecordLength(int format) {
  static const std::uint16_t len[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return format >= 0 && format <= 10 ? len[format] : 0;
}
inline bool lasHasTime(int f) { return f == 1 || f >= 3; }
inline bool lasHasRgb(int f) { return f == 2 || f == 3 || f == 5 || f == 7 || f == 8 || f == 10; }
inline int lasTimeOffset(int f) { return f >= 6 ? 22 : 20; }
inline int lasRgbOffset(int f) { return f >= 6 ? 30 : f == 2 ? 20 : 28; }

// Serializes the header into exactly headerSize bytes (sizeFor(minor)).
std::string encodeLasHeader(const LasHeader& h);

}  // namespace traverse::cloudio
