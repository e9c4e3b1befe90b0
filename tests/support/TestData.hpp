#pragma once
// Helpers for tests: where the real sample files are, and a scratch folder per test.
#include <string>

namespace traverse::test {

// Path of a file under ../shared/data/real (e.g. "rosbag/imu_stationary_serpent.bag").
// Honours the TRAVERSE_SHARED_DATA environment variable.
std::string realData(const std::string& relative);

// A fresh empty folder for the running test, removed at the start of the next run.
std::string scratchDir();

// Source tree root (for resources/ and tests/ fixtures).
std::string sourceDir();

// Runs a shell command; returns its exit code (-1 if it could not run or was killed) and
// fills `output` with its stdout and stderr.
int runCommand(const std::string& command, std::string* output = nullptr);

// Runs a shell command and returns its stdout only (stderr goes where the test's goes).
std::string commandOutput(const std::string& command);

}  // namespace traverse::test
