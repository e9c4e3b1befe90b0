# The .deb that CPack makes: it holds the executable, the desktop entry and the icon, and the
# unpacked executable runs.
add_test(NAME package.deb
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.sh ${CMAKE_BINARY_DIR})
set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 600 RUN_SERIAL ON)
