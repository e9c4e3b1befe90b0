#include "core/TextFile.hpp"

#include <fstream>
#include <sstream>

namespace traverse {

Result<std::string> readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error::io(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error::io(path + ": cannot be read");
  return text.str();
}

}  // namespace traverse
