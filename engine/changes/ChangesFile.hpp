#pragma once
// changes.json read back (what `traverse changes --out DIR` writes, Changes.hpp's
// changesJson): the changes with their boxes in A's world frame, the registration and the
// level of detection. For the window's Changes dock. Pure; O(size of the text).
#include <string>
#include <vector>

#include "changes/Changes.hpp"

namespace traverse::changes {

struct ChangesFile {
  std::vector<Change> changes;  // cells is not in the file (0)
  Registration registration;
  double levelOfDetection = 0.0;  // [m]
  double voxel = 0.0;             // [m]
};

// Error::invalid naming what is wrong ("changes.json: ...") for text that is not such a file.
Result<ChangesFile> readChangesJson(const std::string& text);

// Parses a class name ("added", "removed", "moved", "unobserved").
Result<ChangeClass> parseChangeClass(const std::string& name);

}  // namespace traverse::changes
