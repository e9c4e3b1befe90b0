#pragma once
// Test helpers: a bag's messages as plain values, and file byte helpers.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/bag/BagReader.hpp"

namespace traverse::test {

struct StoredMessage {
  std::string topic;
  std::uint64_t timeNs = 0;
  std::vector<std::uint8_t> bytes;
  bool operator==(const StoredMessage& o) const {
    return topic == o.topic && timeNs == o.timeNs && bytes == o.bytes;
  }
};

inline std::vector<StoredMessage> readAll(const BagReader& reader, const BagQuery& q = {},
                                          const Progress& progress = Progress::none()) {
  std::vector<StoredMessage> out;
  Status s = reader.read(q, [&](const BagMessageView& m) {
    out.push_back({m.connection->topic, m.time.toNsec(),
                   std::vector<std::uint8_t>(m.data, m.data + m.size)});
    return Status{};
  }, progress);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return out;
}

inline std::vector<std::uint8_t> fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), {});
}

inline void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// True when every message of `part` appears in `whole` in the same relative order.
inline bool isSubsequence(const std::vector<StoredMessage>& part,
                          const std::vector<StoredMessage>& whole) {
  std::size_t j = 0;
  for (const auto& m : part) {
    while (j < whole.size() && !(whole[j] == m)) ++j;
    if (j == whole.size()) return false;
    ++j;
  }
  return true;
}

}  // namespace traverse::test
