#include "cli/Args.hpp"

#include <cmath>
#include <sstream>

namespace traverse::cli {

bool parseNumber(const std::string& text, double& value) {
  std::istringstream in(text);
  double v = 0;
  if (!(in >> v) || !in.eof() || !std::isfinite(v)) return false;
  value = v;
  return true;
}

Result<Args> Args::parse(const std::vector<std::string>& argv, const FlagSpec& spec) {
  Args a;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& s = argv[i];
    if (s == "-h" || s == "--help") {
      a.help_ = true;
      continue;
    }
    if (s == "--") {
      a.positional_.insert(a.positional_.end(), argv.begin() + static_cast<long>(i) + 1,
                           argv.end());
      break;
    }
    if (s.size() < 3 || s.rfind("--", 0) != 0) {
      if (s.size() > 1 && s[0] == '-' && !(s[1] >= '0' && s[1] <= '9')) {
        return Error::invalid("unknown flag '" + s + "' (see --help)");
      }
      a.positional_.push_back(s);
      continue;
    }
    std::string key = s.substr(2);
    std::optional<std::string> inlineValue;
    if (const auto eq = key.find('='); eq != std::string::npos) {
      inlineValue = key.substr(eq + 1);
      key = key.substr(0, eq);
    }
    if (spec.switches.count(key)) {
      if (inlineValue) return Error::invalid("flag '--" + key + "' takes no value");
      a.values_[key].push_back("");
      a.ordered_.emplace_back(key, "");
    } else if (spec.options.count(key)) {
      if (!inlineValue) {
        if (i + 1 >= argv.size()) return Error::invalid("flag '--" + key + "' needs a value");
        inlineValue = argv[++i];
      }
      a.values_[key].push_back(*inlineValue);
      a.ordered_.emplace_back(key, *inlineValue);
    } else {
      return Error::invalid("unknown flag '--" + key + "' (see --help)");
    }
  }
  return a;
}

std::optional<std::string> Args::value(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::values(const std::string& flag) const {
  auto it = values_.find(flag);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

}  // namespace traverse::cli
