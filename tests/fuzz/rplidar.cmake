# RPLidar A1 stream parser, seeded with a device stream built from a simulated rover scan
# and its EXPRESS_SCAN capsules (seeds/rplidar/README).
traverse_add_fuzzer(rplidar
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/rplidar_fuzz.cpp
  LIBS traverse_sensors
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/rplidar/health_info_scan.bin
        ${CMAKE_CURRENT_SOURCE_DIR}/seeds/rplidar/health_info_express.bin)
