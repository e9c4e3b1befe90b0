find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(compare_tests
  SOURCES DistancesTest.cpp RegistrationTest.cpp M3c2Test.cpp CompareJsonTest.cpp
  LIBS traverse_compare traverse_sim nlohmann_json::nlohmann_json
  LABELS unit)
