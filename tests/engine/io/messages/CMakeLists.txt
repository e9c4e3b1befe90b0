traverse_add_test(messages_tests
  SOURCES RosSerializationTest.cpp PointCloudConversionTest.cpp
  LIBS traverse_messages traverse_bag
  LABELS unit)
