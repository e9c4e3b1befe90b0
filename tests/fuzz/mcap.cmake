# MCAP files. Seeds: small files McapWriter wrote (see tests/fuzz/seeds/mcap/README) and the
# real rosbag2-written talker.mcap of the shared data (zstd chunk, full summary).
traverse_add_fuzzer(mcap
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/mcap_fuzz.cpp
  LIBS traverse_mcap traverse_rosbag2
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/mcap ${TRAVERSE_SHARED_DATA}/rosbag2_mcap/talker/talker.mcap)
