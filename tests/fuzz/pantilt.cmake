# Pan-tilt LiDAR-Lite line parser, seeded with a device stream of every line type
# (seeds/pantilt/README).
traverse_add_fuzzer(pantilt
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/pantilt_fuzz.cpp
  LIBS traverse_sensors
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/pantilt/station.txt)
