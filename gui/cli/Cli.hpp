#pragma once
// The headless `traverse SUBCOMMAND ...` front end (DESIGN section 5). Progress goes to
// `err`, the result summary to `out`; the exit code is 0 on success, 1 when the work
// failed (bad or damaged input), 2 on a usage error.
#include <iosfwd>
#include <string>
#include <vector>

namespace traverse::cli {

// True when argv names a subcommand or a global flag (so the window must not open).
bool wantsCli(const std::vector<std::string>& args);

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace traverse::cli
