find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(slam_tests
  SOURCES SlamConfigTest.cpp GeometryTest.cpp SlamRunTest.cpp RecoveryFilterTest.cpp
          LevellingTest.cpp
          ../sim/NearestNeighbour.cpp
  LIBS traverse_slam traverse_sim traverse_cloudio traverse_cli nlohmann_json::nlohmann_json
  LABELS slam)
traverse_add_test(rover_slam_tests
  SOURCES RoverSlamTest.cpp RoverExtrinsicsTest.cpp LineMap2dTest.cpp
  LIBS traverse_slam traverse_sim traverse_measure traverse_cloudio traverse_bag traverse_messages
       nlohmann_json::nlohmann_json
  LABELS slam)
traverse_add_test(slam_corridor_tests
  SOURCES SlamCorridorTest.cpp
  LIBS traverse_slam traverse_spatial traverse_sim traverse_measure traverse_cloudio nlohmann_json::nlohmann_json
  LABELS slam)
traverse_add_test(slam_packet_tests
  SOURCES PacketInputTest.cpp
  LIBS traverse_slam traverse_sim traverse_bag traverse_cloudio
  LABELS slam)
traverse_add_test(slam_recording_tests
  SOURCES RecordingFormatsTest.cpp
  LIBS traverse_slam traverse_sim traverse_recording
  LABELS slam)
