find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(segment_tests
  SOURCES PlanesTest.cpp PlanesCliTest.cpp PlanePairTest.cpp
  LIBS traverse_segment traverse_sim traverse_cloudio traverse_cli nlohmann_json::nlohmann_json
  LABELS unit)
