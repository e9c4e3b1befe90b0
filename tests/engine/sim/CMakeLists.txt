find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(sim_tests
  SOURCES SceneTest.cpp EpochTest.cpp SensorTest.cpp SessionTest.cpp RigTest.cpp
          LrfRigTest.cpp PeopleTest.cpp PacketTest.cpp RigLossTest.cpp NearestNeighbour.cpp
  LIBS traverse_sim traverse_sensors traverse_bag traverse_cloudio nlohmann_json::nlohmann_json
       opencv_core opencv_imgproc opencv_imgcodecs
  LABELS sim)
