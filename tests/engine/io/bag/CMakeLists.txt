traverse_add_test(bag_tests
  SOURCES BagReaderTest.cpp BagWriterTest.cpp BagDamageTest.cpp BagInfoTest.cpp
  LIBS traverse_bag traverse_messages
  LABELS unit)
