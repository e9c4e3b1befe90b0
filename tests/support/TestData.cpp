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

namespace {

// The scratch folders this process made. At exit the process's own (processScratchDir) go
// always; a test's go when every test of the process passed, so a green run leaves no
// outputs behind (a suite run wrote ~2 GB of them) and a red one keeps them to look at.
struct ScratchFolders {
  std::vector<std::string> always, ifPassed;
};

ScratchFolders& scratchFolders() {
  static ScratchFolders folders;
  return folders;
}

void removeScratchFolders() {
  if (const char* keep = std::getenv("TRAVERSE_KEEP_SCRATCH"); keep && *keep) return;
  std::error_code ec;
  for (const auto& f : scratchFolders().always) std::filesystem::remove_all(f, ec);
  if (!::testing::UnitTest::GetInstance()->Passed()) return;
  for (const auto& f : scratchFolders().ifPassed) std::filesystem::remove_all(f, ec);
}

std::string makeScratchDir(const std::string& name, bool always) {
  // A second run of the same test beside the first (the CPU-independence check) tags its
  // folders so the two never clear each other's.
  const char* tag = std::getenv("TRAVERSE_SCRATCH_TAG");
  const std::string folder = tag && *tag ? name + "." + tag : name;
  const auto dir = std::filesystem::path(workDir()) / "scratch" / folder;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto& folders = scratchFolders();
  // Made before the first registration, the gtest singleton outlives the handler.
  ::testing::UnitTest::GetInstance();
  if (folders.always.empty() && folders.ifPassed.empty()) std::atexit(removeScratchFolders);
  (always ? folders.always : folders.ifPassed).push_back(dir.string());
  return dir.string();
}

}  // namespace

std::string scratchDir(const std::string& name) { return makeScratchDir(name, false); }

std::string processScratchDir(const std::string& name) {
  return makeScratchDir(name + "." + std::to_string(::getpid()), true);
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
