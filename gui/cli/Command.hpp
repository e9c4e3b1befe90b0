#pragma once
// One `traverse` subcommand: its name, a one-line summary for `traverse --help`, the full
// help text for `traverse NAME --help`, its flags, and the function that runs it.
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "cli/Args.hpp"
#include "core/Progress.hpp"

namespace traverse::cli {

struct Context {
  std::ostream& out;   // the result summary
  std::ostream& err;   // progress, warnings and the one-line error
  const Progress& progress;
};

struct Command {
  std::string name;
  std::string summary;
  std::string help;  // usage line first, then the flags
  FlagSpec flags;
  std::function<int(const Args&, Context&)> run;  // returns the exit code
};

// Exit codes shared by every subcommand.
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;  // the work failed: bad, damaged or unsupported input
constexpr int kExitUsage = 2;   // wrong flags or arguments

// Prints "traverse NAME: MESSAGE" and returns `code`.
int fail(Context& ctx, const std::string& command, const std::string& message,
         int code = kExitFailed);

// --FLAG as a number into `value` (kept when the flag is absent). A value that is no number,
// or negative when `nonNegative`, prints a usage error for `command` and returns false.
bool numberOption(const Args& args, const std::string& flag, double& value, Context& ctx,
                  const std::string& command, bool nonNegative = true);

// Reports an engine error: an Invalid one (the user asked for something impossible, such as
// an unknown scene) is a usage error (2); any other is a failed job (1).
int fail(Context& ctx, const std::string& command, const Error& error);

std::vector<Command> infoCommands();
std::vector<Command> bagCommands();
std::vector<Command> convertCommands();
std::vector<Command> simulateCommands();
std::vector<Command> sectionCommands();
std::vector<Command> slamCommands();
std::vector<Command> filterCommands();
std::vector<Command> planesCommands();
std::vector<Command> labelsCommands();
std::vector<Command> classifyCommands();
std::vector<Command> compareCommands();
std::vector<Command> emulateCommands();
std::vector<Command> recordCommands();
std::vector<Command> floorplanCommands();
std::vector<Command> exportCommands();
std::vector<Command> indexCommands();
std::vector<Command> changesCommands();
std::vector<Command> meshCommands();
std::vector<Command> asbuiltCommands();

}  // namespace traverse::cli
