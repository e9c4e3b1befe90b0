find_package(GTest REQUIRED)
include(GoogleTest)

# traverse_add_test(NAME SOURCES a.cpp ... LIBS lib ... [LABELS l ...])
# One GoogleTest executable; each TEST becomes a ctest entry. Tests find the real sample
# files through TRAVERSE_SHARED_DATA and write into a per-test temporary folder.
function(traverse_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} traverse_testsim traverse_testsupport GTest::gtest_main)
  traverse_warnings(${name})
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA}")
endfunction()

add_library(traverse_testsupport STATIC support/TestData.cpp)
target_include_directories(traverse_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(traverse_testsupport PUBLIC GTest::gtest traverse_core)
target_compile_definitions(traverse_testsupport PUBLIC
  TRAVERSE_SHARED_DATA_DEFAULT="${TRAVERSE_SHARED_DATA}"
  TRAVERSE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TRAVERSE_TEST_WORK_DIR="${CMAKE_BINARY_DIR}/tests/work")

# Simulated sessions cached in the build tree, keyed by the simulator's libraries and settings.
add_library(traverse_testsim STATIC support/SimSessions.cpp support/SceneReference.cpp)
target_link_libraries(traverse_testsim PUBLIC traverse_testsupport traverse_sim)
set(traverse_sim_libraries)
foreach(lib traverse_sim traverse_core traverse_messages traverse_bag traverse_cloudio
    traverse_sensors)
  list(APPEND traverse_sim_libraries "$<TARGET_FILE:${lib}>")
endforeach()
target_compile_definitions(traverse_testsim PRIVATE
  "TRAVERSE_SIM_LIBRARIES=\"$<JOIN:${traverse_sim_libraries},|>\"")

add_subdirectory(engine)
add_subdirectory(fuzz)
add_subdirectory(interop)
add_subdirectory(cli)
add_subdirectory(package)
if(TRAVERSE_BUILD_GUI)
  add_subdirectory(gui)
endif()
if(TRAVERSE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
