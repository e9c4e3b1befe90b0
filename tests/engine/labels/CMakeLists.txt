# The SLAM sessions come from the changes tests' helper (EpochSessions: simulate, run the
# SLAM once per simulator build, cache beside the sessions).
traverse_add_test(labels_tests
  SOURCES LabelsSurveyTest.cpp LabelsInputTest.cpp ../changes/EpochSessions.cpp
  LIBS traverse_labels traverse_compare traverse_slam traverse_sim traverse_cloudio
  LABELS unit)
target_include_directories(labels_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../changes)
traverse_add_test(labels_cli_tests
  SOURCES LabelsCliTest.cpp ../changes/EpochSessions.cpp
  LIBS traverse_labels traverse_cli traverse_slam traverse_cloudio
  LABELS cli)
target_include_directories(labels_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../changes)
