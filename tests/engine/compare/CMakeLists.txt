traverse_add_test(compare_tests
  SOURCES DistancesTest.cpp RegistrationTest.cpp M3c2Test.cpp
  LIBS traverse_compare traverse_sim
  LABELS unit)
