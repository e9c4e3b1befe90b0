find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(bim_tests
  SOURCES FloorPlanTest.cpp PlanTruth.cpp ModelChecks.cpp
  LIBS traverse_bim traverse_slam traverse_sim traverse_cloudio nlohmann_json::nlohmann_json
  LABELS bim slam interop)
traverse_add_test(ifc_tests
  SOURCES IfcTest.cpp ModelChecks.cpp
  LIBS traverse_bim traverse_sim traverse_cli
  LABELS bim interop)
target_include_directories(ifc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
target_include_directories(bim_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
