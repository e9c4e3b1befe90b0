traverse_add_test(mcap_tests
  SOURCES McapReaderTest.cpp
  LIBS traverse_mcap traverse_rosbag2
  LABELS io mcap)
traverse_add_test(mcap_interop_tests
  SOURCES McapInteropTest.cpp
  LIBS traverse_mcap
  LABELS io mcap interop)
target_include_directories(mcap_interop_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
