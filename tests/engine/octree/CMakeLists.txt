# The EPT octree: builder and reader on generated buildings, real LAS files, damaged and
# foreign EPT folders (Entwine's own, shipped with npm's potree-core).
traverse_add_test(octree_tests
  SOURCES EptTest.cpp NodeSelectionTest.cpp
  LIBS traverse_octree traverse_cloudio
  LABELS unit)

# Outside readers on our EPT: copc.js + Potree's decoder (npm) and a numpy reader written from
# the spec (tests/interop/ept_read.js, ept_spec_check.py). A missing npm reader fails.
find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(octree_interop_tests
  SOURCES EptInteropTest.cpp
  LIBS traverse_octree traverse_cloudio nlohmann_json::nlohmann_json
  LABELS interop)
target_include_directories(octree_interop_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
