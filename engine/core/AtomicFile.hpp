#pragma once
// Writes a whole text file so that readers see the old file or the new one, never half of
// it: the text goes to PATH.tmp, which is then renamed onto PATH (atomic on POSIX file
// systems). On failure PATH is left as it was and PATH.tmp is removed.
#include <string>

#include "core/Result.hpp"

namespace traverse {

Status writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace traverse
