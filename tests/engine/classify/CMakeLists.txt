# The classifier trained on one simulated scene's reference, scored on another (held out).
traverse_add_test(classify_tests
  SOURCES ClassifyTest.cpp
  LIBS traverse_classify traverse_labels traverse_sim
  LABELS unit)
traverse_add_test(classify_cli_tests
  SOURCES ClassifyCliTest.cpp
  LIBS traverse_classify traverse_cli traverse_cloudio
  LABELS cli)
