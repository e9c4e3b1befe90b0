find_package(nlohmann_json 3 REQUIRED)
# One ctest entry for the whole executable (not one per TEST): the fixture simulates the
# corridor-55m reference once per process, so per-test processes would repeat it 17 times.
add_executable(measure_tests
  CorridorSectionTest.cpp MeasurementsTest.cpp ExportTest.cpp MeasureFixture.cpp)
target_link_libraries(measure_tests PRIVATE traverse_measure traverse_sim traverse_cloudio
  traverse_cli nlohmann_json::nlohmann_json traverse_testsupport GTest::gtest_main)
target_include_directories(measure_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
traverse_warnings(measure_tests)
add_test(NAME measure.all COMMAND measure_tests)
set_tests_properties(measure.all PROPERTIES LABELS measure TIMEOUT 900
  ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA}")
