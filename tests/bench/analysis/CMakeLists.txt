# Cloud comparison beside CloudCompare (run.sh): compare_bench writes the two scans of a
# generated office floor and times the engine's C2C and ICP in-process.
add_executable(compare_bench CompareBench.cpp)
target_link_libraries(compare_bench PRIVATE traverse_compare traverse_cloudio)
traverse_warnings(compare_bench)
