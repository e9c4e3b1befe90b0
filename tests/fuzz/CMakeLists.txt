# Fuzz targets. Each target is one file defining LLVMFuzzerTestOneInput.
# - With TRAVERSE_BUILD_FUZZERS=ON and clang: a real libFuzzer binary (coverage-guided).
# - Always: a "<name>_replay" binary that feeds the seed files and a fixed, seeded set of
#   mutations of them (truncations, bit flips, byte runs) through the target; ctest runs it,
#   so every test run exercises the parsers on thousands of damaged inputs.
# traverse_add_fuzzer(NAME SOURCE file.cpp LIBS ... SEEDS file-or-dir ...)
function(traverse_add_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE" "LIBS;SEEDS" ${ARGN})
  add_executable(${name}_replay ${F_SOURCE} ReplayMain.cpp)
  target_link_libraries(${name}_replay PRIVATE ${F_LIBS})
  traverse_warnings(${name}_replay)
  add_test(NAME fuzz_replay.${name} COMMAND ${name}_replay --mutations 3000 ${F_SEEDS})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  if(TRAVERSE_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_executable(${name}_fuzzer ${F_SOURCE})
    target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name}_fuzzer PRIVATE ${F_LIBS})
  endif()
endfunction()

foreach(target bag vlp16 cloud rosbag2 mcap scip2 rplidar pantilt ept)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${target}.cmake)
endforeach()
