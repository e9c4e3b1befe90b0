# The EPT indexing benchmark (run.sh): a generated building of 1, 10 and 30 M points.
add_executable(octree_bench_gen BuildingGen.cpp)
target_include_directories(octree_bench_gen PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine/octree)
target_link_libraries(octree_bench_gen PRIVATE traverse_cloudio)
traverse_warnings(octree_bench_gen)
