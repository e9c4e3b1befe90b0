# Benchmarks: built with the project, never part of the test run. installer/bench.sh runs
# them and the peer tools side by side and prints the figures.
find_package(benchmark QUIET)
include_directories(${CMAKE_CURRENT_SOURCE_DIR})  # BenchClock.hpp, shared by the benchmarks
foreach(area analysis bag cloud filters images octree sensors sim slam)
  add_subdirectory(${area})
endforeach()
add_subdirectory(devices)  # bench_record (issue 12)
if(TRAVERSE_BUILD_GUI)
  add_subdirectory(gui)
endif()
