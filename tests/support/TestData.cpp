#include "TestData.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace traverse::test {

std::string realData(const std::string& relative) {
  const char* env = std::getenv("TRAVERSE_SHARED_DATA");
  const std::string root = (env && *env) ? env : TRAVERSE_SHARED_DATA_DEFAULT;
  return root + "/" + relative;
}

std::string scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "misc";
  const auto dir = std::filesystem::temp_directory_path() / "traverse-tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string sourceDir() { return TRAVERSE_SOURCE_DIR; }

}  // namespace traverse::test
