#pragma once
// The emulators' injected faults (a silence, an unplugged link) each run over one window of
// the emulated session's time: [at, at + length), none when `at` < 0 (the settings' default).
#include <string>

#include "core/Result.hpp"

namespace traverse::devices {

inline bool inFaultWindow(double t, double at, double length) {
  return at >= 0 && t >= at && t < at + length;
}

// The settings' check of one window: `what` ("a silence") needs a length > 0 s when it is on.
inline Status checkFaultWindow(double at, double length, const std::string& what) {
  if (at >= 0 && !(length > 0)) return Error::invalid(what + " needs a length > 0 s");
  return {};
}

}  // namespace traverse::devices
