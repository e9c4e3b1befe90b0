traverse_add_test(rosbag2_tests
  SOURCES
    Rosbag2ReaderTest.cpp
    CdrMessagesTest.cpp
  LIBS traverse_rosbag2
  LABELS io rosbag2)
