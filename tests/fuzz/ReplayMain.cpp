// Replays seed inputs and deterministic mutations of them through LLVMFuzzerTestOneInput,
// so that the ordinary test run exercises every parser on damaged data without libFuzzer.
// Usage: NAME_replay [--mutations N] FILE_OR_DIR...
// Seeds are taken in argument order, a folder's files sorted by name, so the mutations are
// the same on every filesystem. Only a crash fails a plain build; installer/test.sh also
// runs the replays built with ASan + UBSan (build-sanitize/), where an overread, a leak or
// undefined behaviour fails them too.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::uint8_t> readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void run(const std::vector<std::uint8_t>& bytes) {
  // Copy into an exactly-sized heap buffer so that sanitizers catch overreads.
  std::vector<std::uint8_t> exact(bytes);
  LLVMFuzzerTestOneInput(exact.empty() ? nullptr : exact.data(), exact.size());
}

std::vector<std::uint8_t> mutate(const std::vector<std::uint8_t>& seed, std::mt19937_64& rng) {
  std::vector<std::uint8_t> m(seed);
  if (m.empty()) return m;
  std::uniform_int_distribution<std::size_t> pos(0, m.size() - 1);
  switch (rng() % 5) {
    case 0:  // truncate
      m.resize(pos(rng));
      break;
    case 1:  // flip a few bits
      for (int k = 0; k < 1 + static_cast<int>(rng() % 8); ++k) m[pos(rng)] ^= 1u << (rng() % 8);
      break;
    case 2: {  // overwrite a run with 0x00 or 0xFF (lengths and offsets go wild)
      const std::size_t at = pos(rng);
      const std::size_t len = std::min<std::size_t>(m.size() - at, 1 + rng() % 16);
      std::memset(m.data() + at, (rng() & 1) ? 0xFF : 0x00, len);
      break;
    }
    case 3: {  // random 32-bit value somewhere (a length field, perhaps)
      const std::size_t at = pos(rng);
      const std::uint32_t v = static_cast<std::uint32_t>(rng());
      for (std::size_t k = 0; k < 4 && at + k < m.size(); ++k) m[at + k] = (v >> (8 * k)) & 0xFF;
      break;
    }
    default: {  // cut a hole in the middle
      const std::size_t at = pos(rng);
      const std::size_t len = std::min<std::size_t>(m.size() - at, 1 + rng() % 4096);
      m.erase(m.begin() + static_cast<long>(at), m.begin() + static_cast<long>(at + len));
      break;
    }
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  int mutations = 1000;
  std::vector<std::vector<std::uint8_t>> seeds;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--mutations") == 0 && i + 1 < argc) {
      mutations = std::atoi(argv[++i]);
      continue;
    }
    const std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;  // directory order differs by filesystem
      for (const auto& e : std::filesystem::directory_iterator(p)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      for (const auto& f : files) seeds.push_back(readFile(f));
    } else if (std::filesystem::is_regular_file(p)) {
      seeds.push_back(readFile(p));
    } else {
      std::fprintf(stderr, "fuzz replay: no such seed '%s'\n", argv[i]);
      return 2;
    }
  }
  if (seeds.empty()) {
    std::fprintf(stderr, "fuzz replay: no seeds given\n");
    return 2;
  }
  std::mt19937_64 rng(20261213);
  run({});
  for (const auto& s : seeds) run(s);
  for (int k = 0; k < mutations; ++k) run(mutate(seeds[static_cast<std::size_t>(k) % seeds.size()], rng));
  std::printf("fuzz replay: %zu seeds, %d mutations, no crash\n", seeds.size(), mutations);
  return 0;
}
