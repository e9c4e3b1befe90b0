#pragma once
// A small flag parser for the `traverse` subcommands: positional arguments, `--flag`,
// `--key value` and `--key=value`, repeated keys kept in order. Unknown flags are an error
// so that a typo never silently does the default.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/Result.hpp"

namespace traverse::cli {

struct FlagSpec {
  std::set<std::string> switches;  // flags without a value (--skip-first)
  std::set<std::string> options;   // flags with a value (--out DIR)
};

// A whole finite number ("1.5", "-2", "1e-3"); false for text with anything else in it.
bool parseNumber(const std::string& text, double& value);

class Args {
 public:
  static Result<Args> parse(const std::vector<std::string>& argv, const FlagSpec& spec);

  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& flag) const { return values_.count(flag) > 0; }
  std::optional<std::string> value(const std::string& flag) const;
  std::vector<std::string> values(const std::string& flag) const;  // every occurrence
  // Every flag with its value ("" for a switch) in the order given on the command line.
  const std::vector<std::pair<std::string, std::string>>& ordered() const { return ordered_; }
  bool helpRequested() const { return help_; }

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::pair<std::string, std::string>> ordered_;
  bool help_ = false;
};

}  // namespace traverse::cli
