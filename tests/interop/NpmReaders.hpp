#pragma once
// The npm readers the interop tests run under node (installer/npm-packages.txt: loaders.gl
// for LAS and PCD, dxf-parser for DXF), installed globally by installer/install-deps.sh.
// The README promises these checks, so a missing reader fails its test with one sentence
// saying what to run; it is never a skip. Every reader is looked up the same way.
#include <string>
#include <vector>

#include "TestData.hpp"

namespace traverse::test {

// The global node_modules folder (`npm root -g`) when node loads every one of `modules`
// from it; empty when npm, node or a module is missing.
inline std::string npmRootWith(const std::vector<std::string>& modules) {
  std::string root = commandOutput("npm root -g 2>/dev/null");
  while (!root.empty() && (root.back() == '\n' || root.back() == '\r')) root.pop_back();
  if (root.empty()) return {};
  std::string script;
  for (const auto& m : modules) script += "require('" + m + "');";
  const int rc = runCommand("NODE_PATH='" + root + "' node -e \"" + script + "\"");
  return rc == 0 ? root : std::string();
}

// The failure of a test whose reader is missing.
inline std::string npmReaderMissing(const std::string& reader) {
  return reader + " is not installed where node finds it (npm root -g): run " +
         "installer/install-deps.sh";
}

}  // namespace traverse::test
