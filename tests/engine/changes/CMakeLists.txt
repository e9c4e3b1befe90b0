find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(changes_tests
  SOURCES ChangesTest.cpp EpochSessions.cpp SeminarEpochsTest.cpp ChangesCliTest.cpp PeopleTest.cpp
    ChangesFileTest.cpp
  LIBS traverse_changes traverse_slam traverse_sim traverse_cloudio traverse_cli
       nlohmann_json::nlohmann_json
  LABELS changes slam)
