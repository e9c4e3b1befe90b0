# The EPT octree: builder and reader on generated buildings, real LAS files, damaged and
# foreign EPT folders (Entwine's own, shipped with npm's potree-core).
traverse_add_test(octree_tests
  SOURCES EptTest.cpp
  LIBS traverse_octree traverse_cloudio
  LABELS unit)

