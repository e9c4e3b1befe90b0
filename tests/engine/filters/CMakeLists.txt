traverse_add_test(filters_tests
  SOURCES CloudFiltersTest.cpp
  LIBS traverse_filters traverse_sensors
  LABELS unit)
