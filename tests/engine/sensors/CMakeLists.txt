traverse_add_test(sensors_tests
  SOURCES
    Vlp16DecoderTest.cpp
    Vlp16EncoderTest.cpp
    VelodyneCalibrationTest.cpp
    PcapReaderTest.cpp
    NebulaVlp16Test.cpp
    VelodyneClockTest.cpp
    Scip2Test.cpp
    RplidarTest.cpp
    PanTiltTest.cpp
  LIBS traverse_sensors traverse_rosbag2
  LABELS sensors)
