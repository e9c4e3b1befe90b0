traverse_add_test(project_tests
  SOURCES ProjectTest.cpp
  LIBS traverse_project traverse_slam
  LABELS unit)
