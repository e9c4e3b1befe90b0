find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(measure_tests
  SOURCES CorridorSectionTest.cpp MeasurementsTest.cpp ExportTest.cpp MeasureFixture.cpp
  LIBS traverse_measure traverse_sim traverse_cloudio traverse_cli nlohmann_json::nlohmann_json
  LABELS measure)
