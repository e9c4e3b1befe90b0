traverse_add_test(segment_tests
  SOURCES PlanesTest.cpp
  LIBS traverse_segment traverse_sim
  LABELS unit)
