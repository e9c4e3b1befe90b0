# bench_bag: bag read throughput, Traverse vs python3-rosbag. Run tests/bench/bag/run.sh.
add_executable(bench_bag BagBench.cpp)
target_link_libraries(bench_bag PRIVATE traverse_bag traverse_messages)
traverse_warnings(bench_bag)
