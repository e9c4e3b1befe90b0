cmake_minimum_required(VERSION 3.22)
# C is enabled on purpose: Debian's VTK 9.1 config looks for MPI::MPI_C without it.
project(traverse VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Indoor mobile-mapping and surveying suite")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TRAVERSE_BUILD_GUI "Build the Qt/VTK window (the CLI is always built)" ON)
option(TRAVERSE_BUILD_TESTS "Build the test suite" ON)
option(TRAVERSE_BUILD_BENCHMARKS "Build benchmarks (not part of the test run)" ON)
option(TRAVERSE_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(TRAVERSE_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Ccache)
include(Warnings)
include(Sanitizers)
include(CompressDebugInfo)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

set(TRAVERSE_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "Folder of real sample files used by the tests")

add_subdirectory(engine)
add_subdirectory(devices)
add_subdirectory(plugins)
add_subdirectory(gui)
add_subdirectory(resources)

if(TRAVERSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(CheckLayering)
traverse_check_layering()

include(Packaging)
