# bench_sim: sweeps and rays simulated per second, and the wall time of a 60 s session.
add_executable(bench_sim SimBench.cpp)
target_link_libraries(bench_sim PRIVATE traverse_sim)
traverse_warnings(bench_sim)
