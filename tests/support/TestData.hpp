#pragma once
// Helpers for tests: where the real sample files are, and a scratch folder per test.
#include <string>

namespace traverse::test {

// Path of a file under ../shared/data/real (e.g. "rosbag/imu_stationary_serpent.bag").
// Honours the TRAVERSE_SHARED_DATA environment variable.
std::string realData(const std::string& relative);

// The tests' own folder inside the build tree (<build>/tests/work): scratch folders and the
// cache of simulated sessions live there, so two build folders never share or clobber files
// and nothing is left in the machine's temporary folder.
std::string workDir();

// A fresh empty folder for the running test (<work>/scratch/<suite>.<test>); `name` replaces
// the test's name (outside a test). Removed when the process exits with every test passed
// (kept when one failed, or with TRAVERSE_KEEP_SCRATCH=1), else at the start of the next run
// of the same test.
std::string scratchDir();
std::string scratchDir(const std::string& name);

// A folder of this process only (<work>/scratch/<name>.<pid>), removed when the process
// exits (kept with TRAVERSE_KEEP_SCRATCH=1): for suite fixtures that several test processes
// set up at once.
std::string processScratchDir(const std::string& name);

// Source tree root (for resources/ and tests/ fixtures).
std::string sourceDir();

// Runs a shell command; returns its exit code (-1 if it could not run or was killed) and
// fills `output` with its stdout and stderr.
int runCommand(const std::string& command, std::string* output = nullptr);

// Runs a shell command and returns its stdout only (stderr goes where the test's goes).
std::string commandOutput(const std::string& command);

}  // namespace traverse::test
