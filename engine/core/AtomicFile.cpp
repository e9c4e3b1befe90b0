#include "core/AtomicFile.hpp"

#include <cstdio>
#include <fstream>

namespace traverse {

Status writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Error::io(path + ": cannot be written");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      return Error::io(path + ": writing failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Error::io(path + ": cannot replace the file");
  }
  return {};
}

}  // namespace traverse
