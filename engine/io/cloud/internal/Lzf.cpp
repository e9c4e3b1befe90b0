#include "io/cloud/internal/Lzf.hpp"

#include <cstring>

namespace traverse::cloudio {

bool lzfDecompress(const std::uint8_t* in, std::size_t inSize, std::uint8_t* out,
                   std::size_t outSize) {
  std::size_t ip = 0, op = 0;
  while (ip < inSize) {
    const std::size_t ctrl = in[ip++];
    if (ctrl < 32) {  // literal run
      const std::size_t len = ctrl + 1;
      if (ip + len > inSize || op + len > outSize) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= inSize) return false;
      len += in[ip++];
    }
    len += 2;
    if (ip >= inSize) return false;
    const std::size_t distance = ((ctrl & 0x1F) << 8) + in[ip++] + 1;
    if (distance > op || op + len > outSize) return false;
    const std::size_t ref = op - distance;
    for (std::size_t k = 0; k < len; ++k) out[op + k] = out[ref + k];  // may overlap forward
    op += len;
  }
  return op == outSize;
}

}  // namespace traverse::cloudio
