#pragma once
// The benchmarks' CPU clock: the whole process's CPU time (every thread, user + system) [s].
// On a loaded machine it says what a piece of work costs better than the wall clock does.
#include <sys/resource.h>

namespace traverse::bench {

inline double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace traverse::bench
