#pragma once
// A whole file read into a string (bytes as they are: no newline translation). The one
// reader for the JSON, STEP and text files the engine loads whole; writing goes through
// core/AtomicFile.
#include <string>

#include "core/Result.hpp"

namespace traverse {

// Error::io "PATH: cannot be read" when the file does not open or a read fails.
Result<std::string> readTextFile(const std::string& path);

}  // namespace traverse
