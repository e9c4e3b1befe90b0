#include "cli/Cli.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/Command.hpp"

#ifndef TRAVERSE_VERSION
#define TRAVERSE_VERSION "dev"
#endif

namespace traverse::cli {
namespace {

std::vector<Command> allCommands() {
  std::vector<Command> all;
  for (auto group : {infoCommands, bagCommands, convertCommands, simulateCommands, slamCommands,
                     filterCommands, sectionCommands, planesCommands, labelsCommands,
                     classifyCommands,
                     compareCommands,
                     floorplanCommands, exportCommands, meshCommands, asbuiltCommands, changesCommands,
                     indexCommands,
                     recordCommands, emulateCommands}) {
    auto cmds = group();
    all.insert(all.end(), cmds.begin(), cmds.end());
  }
  return all;
}

const Command* find(const std::vector<Command>& cmds, const std::string& name) {
  for (const auto& c : cmds) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

void printUsage(std::ostream& os, const std::vector<Command>& cmds) {
  os << "Usage: traverse [FILE...]            open the window with these files\n"
        "       traverse COMMAND [ARGS...]    run headless (no display needed)\n\n"
        "Traverse records indoor LiDAR surveys, post-processes them and measures the result.\n\n"
        "Commands:\n";
  for (const auto& c : cmds)
    os << "  " << std::left << std::setw(14) << c.name << c.summary << '\n';
  os << "\nGlobal flags:\n"
        "  -h, --help      this text; 'traverse COMMAND --help' for a command's flags\n"
        "  --version       print the version\n\n"
        "A cloud IN is a cloud file or a SLAM result folder (its cloud.ply is read).\n"
        "Exit codes: 0 success, 1 the work failed (bad or damaged input), 2 usage error.\n";
}

// Progress on stderr: a rewritten line on a terminal, a line per 10 % otherwise (logs).
// Nothing is printed for jobs that finish within the first second, so quick commands stay
// quiet; warnings are always printed.
class StderrProgress {
 public:
  explicit StderrProgress(std::ostream& err) : err_(err), tty_(isatty(STDERR_FILENO) != 0) {}

  Progress make() {
    return Progress([this](double f, const std::string& stage) { report(f, stage); },
                    [this](const std::string& m) { warn(m); });
  }

  void finish() {
    if (tty_ && lastPercent_ >= 0) err_ << '\n';
  }

 private:
  void report(double fraction, const std::string& stage) {
    if (std::chrono::steady_clock::now() - start_ < std::chrono::seconds(1)) return;
    const int percent = static_cast<int>(std::floor(fraction * 100.0));
    if (tty_) {
      if (percent == lastPercent_ && stage == lastStage_) return;
      err_ << "\r" << std::setw(3) << percent << "% " << stage << "\033[K" << std::flush;
    } else {
      if (percent / 10 == lastPercent_ / 10 && stage == lastStage_) return;
      err_ << std::setw(3) << percent << "% " << stage << '\n';
    }
    lastPercent_ = percent;
    lastStage_ = stage;
  }
  void warn(const std::string& message) {
    if (tty_ && lastPercent_ >= 0) err_ << '\n';
    err_ << "warning: " << message << '\n';
    lastPercent_ = tty_ ? -1 : lastPercent_;
  }

  std::ostream& err_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  int lastPercent_ = -1;
  std::string lastStage_;
};

}  // namespace

int fail(Context& ctx, const std::string& command, const std::string& message, int code) {
  ctx.err << "traverse " << command << ": " << message << '\n';
  return code;
}

int fail(Context& ctx, const std::string& command, const Error& error) {
  return fail(ctx, command, error.message,
              error.kind == ErrorKind::Invalid ? kExitUsage : kExitFailed);
}

bool numberOption(const Args& args, const std::string& flag, double& value, Context& ctx,
                  const std::string& command, bool nonNegative) {
  const auto text = args.value(flag);
  if (!text) return true;
  double v = 0;
  if (!parseNumber(*text, v) || (nonNegative && v < 0)) {
    fail(ctx, command,
         "--" + flag + " needs a number" + (nonNegative ? " >= 0" : "") + ", not '" + *text + "'",
         kExitUsage);
    return false;
  }
  value = v;
  return true;
}

bool wantsCli(const std::vector<std::string>& args) {
  if (args.empty()) return false;
  const std::string& first = args.front();
  if (!first.empty() && first[0] == '-') return true;
  if (find(allCommands(), first)) return true;
  // An existing file opens in the window; anything else is a mistyped command.
  std::error_code ec;
  return !std::filesystem::exists(first, ec);
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const auto cmds = allCommands();
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    if (args.size() >= 2 && args[0] == "help") {
      if (const Command* c = find(cmds, args[1])) {
        out << c->help;
        return kExitOk;
      }
    }
    printUsage(out, cmds);
    return kExitOk;
  }
  if (args[0] == "--version") {
    out << "traverse " << TRAVERSE_VERSION << '\n';
    return kExitOk;
  }
  const Command* cmd = find(cmds, args[0]);
  if (!cmd) {
    err << "traverse: unknown command or missing file '" << args[0]
        << "' (see 'traverse --help')\n";
    return kExitUsage;
  }
  auto parsed = Args::parse({args.begin() + 1, args.end()}, cmd->flags);
  StderrProgress printer(err);
  const Progress progress = printer.make();
  Context ctx{out, err, progress};
  if (!parsed) return fail(ctx, cmd->name, parsed.error().message, kExitUsage);
  if (parsed->helpRequested()) {
    out << cmd->help;
    return kExitOk;
  }
  int code = kExitFailed;
  try {
    code = cmd->run(*parsed, ctx);
  } catch (const std::exception& e) {
    printer.finish();
    return fail(ctx, cmd->name, std::string("internal error: ") + e.what());
  }
  printer.finish();
  return code;
}

}  // namespace traverse::cli
