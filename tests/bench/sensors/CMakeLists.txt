# Decode throughput of the Velodyne decoder on the real captures (prints figures).
add_executable(sensors_bench Vlp16Bench.cpp)
target_link_libraries(sensors_bench PRIVATE traverse_sensors)
target_compile_definitions(sensors_bench PRIVATE
  TRAVERSE_SHARED_DATA_DEFAULT="${TRAVERSE_SHARED_DATA}")
traverse_warnings(sensors_bench)
