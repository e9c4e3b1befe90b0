#include "TestData.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <unistd.h>

namespace traverse::test {

std::string realData(const std::string& relative) {
  const char* env = std::getenv("TRAVERSE_SHARED_DATA");
  const std::string root = (env && *env) ? env : TRAVERSE_SHARED_DATA_DEFAULT;
  return root + "/" + relative;
}

std::string workDir() { return TRAVERSE_TEST_WORK_DIR; }

std::string scratchDir(const std::string& name) {
  // A second run of the same test beside the first (the CPU-independence check) tags its
  // folders so the two never clear each other's.
  const char* tag = std::getenv("TRAVERSE_SCRATCH_TAG");
  const std::string folder = tag && *tag ? name + "." + tag : name;
  const auto dir = std::filesystem::path(workDir()) / "scratch" / folder;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

namespace {
std::vector<std::string>& processFolders() {
  static std::vector<std::string> folders;
  return folders;
}
void removeProcessFolders() {
  if (const char* keep = std::getenv("TRAVERSE_KEEP_SCRATCH"); keep && *keep) return;
  std::error_code ec;
  for (const auto& f : processFolders()) std::filesystem::remove_all(f, ec);
}
}  // namespace

std::string processScratchDir(const std::string& name) {
  const std::string dir = scratchDir(name + "." + std::to_string(::getpid()));
  if (processFolders().empty()) std::atexit(removeProcessFolders);
  processFolders().push_back(dir);
  return dir;
}

std::string scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return scratchDir(info ? std::string(info->test_suite_name()) + "." + info->name() : "misc");
}

std::string sourceDir() { return TRAVERSE_SOURCE_DIR; }

namespace {

// Reads all of `command`'s stdout; returns the raw pclose status (-1 if it did not start).
int readPipe(const std::string& command, std::string& out) {
  std::FILE* p = popen(command.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  return pclose(p);
}

}  // namespace

int runCommand(const std::string& command, std::string* output) {
  std::string out;
  const int rc = readPipe(command + " 2>&1", out);
  if (output) *output = out;
  return rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string commandOutput(const std::string& command) {
  std::string out;
  readPipe(command, out);
  return out;
}

}  // namespace traverse::test
