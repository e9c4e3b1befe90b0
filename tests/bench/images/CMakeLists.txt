# bench_images: least-blurred image choice against the simulator's known blur on four
# simulated backpack sessions (hits per session and in all).
find_package(nlohmann_json 3 REQUIRED)
add_executable(bench_images ImageBench.cpp)
target_link_libraries(bench_images PRIVATE traverse_images traverse_sim traverse_bag
                      traverse_messages nlohmann_json::nlohmann_json)
traverse_warnings(bench_images)
