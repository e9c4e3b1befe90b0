find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(cli_tests
  SOURCES CliTest.cpp CompareCliTest.cpp InputCloudTest.cpp
  LIBS traverse_cli nlohmann_json::nlohmann_json
  LABELS "unit;cli")
# The real binary, as a user runs it: exit codes and the one-line errors.
add_test(NAME cli.binary_exit_codes
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes.py $<TARGET_FILE:traverse>)
set_tests_properties(cli.binary_exit_codes PROPERTIES LABELS "cli"
  ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA};QT_QPA_PLATFORM=offscreen")
