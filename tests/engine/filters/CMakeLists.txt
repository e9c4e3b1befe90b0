traverse_add_test(filters_tests
  SOURCES CloudFiltersTest.cpp NormalsTest.cpp SweepImagesTest.cpp
  LIBS traverse_filters traverse_sensors
  LABELS unit)
