find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(pantilt_tests
  SOURCES PanTiltTest.cpp
  LIBS traverse_slam traverse_sim traverse_measure traverse_cloudio nlohmann_json::nlohmann_json
  LABELS slam)
