#pragma once
// Runs the `traverse` command line in-process, as a user would call it, capturing both
// streams. For test targets that link traverse_cli.
#include <sstream>
#include <string>
#include <vector>

#include "cli/Cli.hpp"

namespace traverse::test {

struct CliRun {
  int code;
  std::string out, err;
};

inline CliRun traverseCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli::run(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace traverse::test
