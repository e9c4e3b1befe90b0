#pragma once
// Runs fn(0) ... fn(n - 1) on up to `workers` threads (the calling one included); fn must be
// safe to run concurrently for different indices. Indices are handed out in order, one at a
// time, so the split does not depend on timing only in which thread runs an index: results
// written per index are deterministic. Returns when all are done.
#include <cstddef>
#include <functional>

namespace traverse {

void parallelFor(std::size_t n, const std::function<void(std::size_t)>& fn, int workers = 2);

}  // namespace traverse
