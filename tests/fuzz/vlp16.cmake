# Velodyne packet decoder and pcap reader, seeded with prefixes of the real captures
# (seeds/vlp16/README).
traverse_add_fuzzer(vlp16
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/vlp16_fuzz.cpp
  LIBS traverse_sensors
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/vlp16)
