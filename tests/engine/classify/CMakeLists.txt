# The classifier trained on one simulated scene's reference, scored on another (held out).
traverse_add_test(classify_tests
  SOURCES ClassifyTest.cpp
  LIBS traverse_classify traverse_labels traverse_sim
  LABELS unit)
traverse_add_test(classify_cli_tests
  SOURCES ClassifyCliTest.cpp
  LIBS traverse_classify traverse_cli traverse_cloudio
  LABELS cli)
# On a SLAM cloud of a held-out scene (the SLAM sessions of the labels tests' helper).
traverse_add_test(classify_survey_tests
  SOURCES ClassifySurveyTest.cpp ../changes/EpochSessions.cpp
  LIBS traverse_classify traverse_labels traverse_compare traverse_slam traverse_sim
       traverse_cloudio
  LABELS unit)
target_include_directories(classify_survey_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../changes)
