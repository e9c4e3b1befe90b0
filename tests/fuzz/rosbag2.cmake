# CDR message decoding. Seeds: the first 3 packets of a real VelodyneScan plus small
# generated messages (see tests/fuzz/seeds/rosbag2/README).
traverse_add_fuzzer(rosbag2
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/rosbag2_fuzz.cpp
  LIBS traverse_rosbag2
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/rosbag2)
