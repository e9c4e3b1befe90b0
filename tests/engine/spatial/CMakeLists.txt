traverse_add_test(spatial_tests
  SOURCES PointGridTest.cpp PlaneFitTest.cpp KeyIndexTest.cpp
  LIBS traverse_spatial
  LABELS unit)
