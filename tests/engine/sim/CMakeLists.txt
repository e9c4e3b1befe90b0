find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(sim_tests
  SOURCES SceneTest.cpp SensorTest.cpp SessionTest.cpp NearestNeighbour.cpp
  LIBS traverse_sim traverse_bag traverse_cloudio nlohmann_json::nlohmann_json
  LABELS sim)
