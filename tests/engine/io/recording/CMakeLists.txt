traverse_add_test(recording_tests
  SOURCES RecordingTest.cpp
  LIBS traverse_recording
  LABELS io recording)
