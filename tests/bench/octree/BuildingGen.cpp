// Writes the octree tests' generated building (tests/engine/octree/BuildingCloud.hpp) as a
// binary PLY of N points, streamed in 1 M-point chunks: the input of tests/bench/octree/run.sh.
//   octree_bench_gen N OUT.ply
#include <cstdio>
#include <string>

#include "BuildingCloud.hpp"
#include "io/cloud/CloudWriter.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: octree_bench_gen N OUT.ply\n");
    return 2;
  }
  const std::size_t n = std::stoull(argv[1]);
  traverse::CloudWriter w;
  auto st = w.open(argv[2], traverse::kIntensity | traverse::kColor | traverse::kTime | traverse::kLabel);
  if (st.ok()) {
    traverse::test::generateBuilding(n, 1 << 20, 11, [&](const traverse::PointCloud& c) {
      if (st.ok()) st = w.write(c);
    });
  }
  if (st.ok()) st = w.close();
  if (!st.ok()) {
    std::fprintf(stderr, "octree_bench_gen: %s\n", st.error().message.c_str());
    return 1;
  }
  return 0;
}
