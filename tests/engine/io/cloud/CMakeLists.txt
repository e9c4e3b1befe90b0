add_library(traverse_cloud_testutil STATIC CloudTestUtil.cpp)
target_link_libraries(traverse_cloud_testutil PUBLIC traverse_core traverse_testsupport)
target_include_directories(traverse_cloud_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

traverse_add_test(cloudio_tests
  SOURCES CloudRealFilesTest.cpp CloudRoundTripTest.cpp CloudBadInputTest.cpp
  LIBS traverse_cloudio traverse_cloud_testutil
  LABELS unit)

# Third-party readers on our files (CloudCompare, loaders.gl). A missing CloudCompare skips
# its test; missing loaders.gl fails (tests/interop/NpmReaders.hpp, installer/install-deps.sh).
traverse_add_test(cloudio_interop_tests
  SOURCES CloudInteropTest.cpp
  LIBS traverse_cloudio traverse_cloud_testutil
  LABELS interop)
target_include_directories(cloudio_interop_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
