# bench_slam: the whole SLAM post-process of a simulated 60 s corridor walk (ATE, sweeps/s,
# real-time factor) beside a frame-to-frame point-to-point ICP baseline on the same bag.
add_executable(bench_slam SlamBench.cpp)
target_link_libraries(bench_slam PRIVATE traverse_slam traverse_sim traverse_bag traverse_messages)
traverse_warnings(bench_slam)
