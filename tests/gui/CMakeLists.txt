# tests/gui: the window end to end under a virtual X server (Xvfb + Mesa llvmpipe renders
# VTK's OpenGL 3.2 core context; Qt's "offscreen" platform has no GL for VTK).
if(NOT TARGET traverse_window)
  return()
endif()
find_package(Qt5 5.15 REQUIRED COMPONENTS Gui Test)
find_program(XVFB_RUN xvfb-run)

add_executable(gui_tests
  WindowTest.cpp
  BagFixture.cpp
  ImageChecks.cpp
  RoomScan.cpp)
set_target_properties(gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(gui_tests PRIVATE traverse_window traverse_bag traverse_messages traverse_recording
  Qt5::Test)
target_include_directories(gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gui_tests PRIVATE
  TRAVERSE_SHARED_DATA_DEFAULT="${TRAVERSE_SHARED_DATA}"
  TRAVERSE_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
traverse_warnings(gui_tests)

if(XVFB_RUN)
  set(gui_display ${XVFB_RUN} -a -s "-screen 0 1280x1024x24")
else()
  message(STATUS "xvfb-run not found: the GUI tests need a running X display")
  set(gui_display)
endif()
# The GUI tests' TIMEOUT 300 is a hang guard, not a speed bound: measured in a full ctest -j2
# run on this 2-core machine (Mesa llvmpipe), gui.window 6.9 s, gui.measure 29.6 s,
# gui.slam 29.8 s, gui.project 6.5 s (issue 15 saw 102-108 s on a loaded machine), so a
# machine 3 times slower than that still passes.
add_test(NAME gui.window COMMAND ${gui_display} $<TARGET_FILE:gui_tests>)
set_tests_properties(gui.window PROPERTIES
  LABELS gui
  TIMEOUT 300
  ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA};QT_QPA_PLATFORM=xcb")

# Measuring and sections on the simulated lab-13m (truth from engine/sim).
add_executable(gui_measure_tests MeasureWindowTest.cpp ImageChecks.cpp)
set_target_properties(gui_measure_tests PROPERTIES AUTOMOC ON)
target_link_libraries(gui_measure_tests PRIVATE traverse_window traverse_sim traverse_cloudio
  Qt5::Test)
target_include_directories(gui_measure_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gui_measure_tests PRIVATE
  TRAVERSE_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
traverse_warnings(gui_measure_tests)
add_test(NAME gui.measure COMMAND ${gui_display} $<TARGET_FILE:gui_measure_tests>)
set_tests_properties(gui.measure PROPERTIES
  LABELS gui
  TIMEOUT 300
  ENVIRONMENT "QT_QPA_PLATFORM=xcb")

# The SLAM Post-process dialog, composition tree and image pair on a simulated lab-13m walk.
add_executable(gui_slam_tests SlamWindowTest.cpp ImageChecks.cpp)
set_target_properties(gui_slam_tests PROPERTIES AUTOMOC ON)
target_link_libraries(gui_slam_tests PRIVATE traverse_window traverse_sim traverse_slam
  traverse_cloudio Qt5::Test)
target_include_directories(gui_slam_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gui_slam_tests PRIVATE
  TRAVERSE_SHARED_DATA_DEFAULT="${TRAVERSE_SHARED_DATA}"
  TRAVERSE_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
traverse_warnings(gui_slam_tests)
add_test(NAME gui.slam COMMAND ${gui_display} $<TARGET_FILE:gui_slam_tests>)
set_tests_properties(gui.slam PROPERTIES
  LABELS gui
  TIMEOUT 300
  ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA};QT_QPA_PLATFORM=xcb")

# Tools > Filter… on the simulated lab-13m with outliers (preview, apply, undo).
add_executable(gui_filter_tests FilterWindowTest.cpp ImageChecks.cpp)
set_target_properties(gui_filter_tests PROPERTIES AUTOMOC ON)
target_link_libraries(gui_filter_tests PRIVATE traverse_window traverse_filters traverse_spatial
  traverse_sim traverse_cloudio Qt5::Test)
target_include_directories(gui_filter_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gui_filter_tests PRIVATE
  TRAVERSE_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
traverse_warnings(gui_filter_tests)
add_test(NAME gui.filter COMMAND ${gui_display} $<TARGET_FILE:gui_filter_tests>)
set_tests_properties(gui.filter PROPERTIES
  LABELS gui
  TIMEOUT 300
  ENVIRONMENT "QT_QPA_PLATFORM=xcb")

# `traverse simple.las` starts and shows the cloud: a screen grabber watches the X screen.
# Its 30 s wait for the first software-GL frame: measured 1.9 s for the whole test (the
# grabber prints when the points appeared), a margin of 15 times.
add_executable(gui_screen_grab ScreenGrab.cpp ImageChecks.cpp)
target_link_libraries(gui_screen_grab PRIVATE Qt5::Gui Qt5::Test)
target_compile_definitions(gui_screen_grab PRIVATE
  TRAVERSE_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
traverse_warnings(gui_screen_grab)
add_dependencies(gui_tests gui_screen_grab)
if(XVFB_RUN AND TARGET traverse)
  add_test(NAME gui.startup COMMAND ${gui_display} sh ${CMAKE_CURRENT_SOURCE_DIR}/startup.sh
    $<TARGET_FILE:traverse> $<TARGET_FILE:gui_screen_grab>
    ${TRAVERSE_SHARED_DATA}/pointcloud/las/simple.las traverse_simple_las_screen)
  set_tests_properties(gui.startup PROPERTIES LABELS gui TIMEOUT 120
    ENVIRONMENT "QT_QPA_PLATFORM=xcb")
endif()

# Projects (save, reopen in a fresh window, refused files, unsaved changes) and settings.
add_executable(gui_project_tests ProjectWindowTest.cpp ImageChecks.cpp)
set_target_properties(gui_project_tests PROPERTIES AUTOMOC ON)
target_link_libraries(gui_project_tests PRIVATE traverse_window Qt5::Test)
target_include_directories(gui_project_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gui_project_tests PRIVATE
  TRAVERSE_SHARED_DATA_DEFAULT="${TRAVERSE_SHARED_DATA}"
  TRAVERSE_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
traverse_warnings(gui_project_tests)
add_test(NAME gui.project COMMAND ${gui_display} $<TARGET_FILE:gui_project_tests>)
set_tests_properties(gui.project PROPERTIES
  LABELS gui
  TIMEOUT 300
  ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA};QT_QPA_PLATFORM=xcb")
