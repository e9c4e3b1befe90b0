traverse_add_test(sensors_tests
  SOURCES
    Vlp16DecoderTest.cpp
    VelodyneCalibrationTest.cpp
    PcapReaderTest.cpp
    NebulaVlp16Test.cpp
  LIBS traverse_sensors traverse_rosbag2
  LABELS sensors)
