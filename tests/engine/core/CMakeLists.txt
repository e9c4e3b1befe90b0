traverse_add_test(core_tests
  SOURCES PointCloudTest.cpp ProgressTest.cpp TrajectoryTest.cpp
  LIBS traverse_core
  LABELS unit)
