# tests/gui: the window end to end under a virtual X server (Xvfb + Mesa llvmpipe renders
# VTK's OpenGL 3.2 core context; Qt's "offscreen" platform has no GL for VTK).
if(NOT TARGET traverse_window)
  return()
endif()
find_package(Qt5 5.15 REQUIRED COMPONENTS Gui Test)
find_program(XVFB_RUN xvfb-run)

if(XVFB_RUN)
  set(gui_display ${XVFB_RUN} -a -s "-screen 0 1280x1024x24")
else()
  message(STATUS "xvfb-run not found: the GUI tests need a running X display")
  set(gui_display)
endif()

# One window test program: ctest gui.NAME, executable TARGET from SOURCES (+ ImageChecks.cpp,
# WindowFixture.cpp) on the window library and LIBS, under Xvfb. Its TIMEOUT 300 is a hang guard, not a speed
# bound: measured in a full ctest -j2 run on this 2-core machine (Mesa llvmpipe), gui.window
# 6.9 s, gui.measure 29.6 s, gui.slam 29.8 s, gui.project 6.5 s, gui.filter 10 s (issue 15
# saw 102-108 s on a loaded machine), gui.planes 27-38 s, gui.compare 35-75 s, gui.changes 10-16 s
# (issue 13, a machine shared by four builds), so a machine 3 times slower still passes.
function(traverse_gui_test name)
  cmake_parse_arguments(T "" "TARGET" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_TARGET} ${T_SOURCES} ImageChecks.cpp WindowFixture.cpp)
  set_target_properties(${T_TARGET} PROPERTIES AUTOMOC ON)
  target_link_libraries(${T_TARGET} PRIVATE traverse_window ${T_LIBS} Qt5::Test)
  target_include_directories(${T_TARGET} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                              ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${T_TARGET} PRIVATE
    TRAVERSE_SHARED_DATA_DEFAULT="${TRAVERSE_SHARED_DATA}"
    TRAVERSE_GUI_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
  traverse_warnings(${T_TARGET})
  add_test(NAME gui.${name} COMMAND ${gui_display} $<TARGET_FILE:${T_TARGET}>)
  set_tests_properties(gui.${name} PROPERTIES
    LABELS gui
    TIMEOUT 300
    ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA};QT_QPA_PLATFORM=xcb")
endfunction()

# The window on the real sample files (open, colour, layers, views, picking, drag and drop).
traverse_gui_test(window TARGET gui_tests
  SOURCES WindowTest.cpp BagFixture.cpp RoomScan.cpp
  LIBS traverse_bag traverse_messages traverse_recording)

# Measuring and sections on the simulated lab-13m (truth from engine/sim).
traverse_gui_test(measure TARGET gui_measure_tests
  SOURCES MeasureWindowTest.cpp SimulatedLab.cpp LIBS traverse_sim traverse_cloudio)

# The SLAM Post-process dialog, composition tree and image pair on a simulated lab-13m walk.
traverse_gui_test(slam TARGET gui_slam_tests
  SOURCES SlamWindowTest.cpp LIBS traverse_sim traverse_slam traverse_cloudio)

# Tools > Filter… on the simulated lab-13m with outliers (preview, apply, undo).
traverse_gui_test(filter TARGET gui_filter_tests
  SOURCES FilterWindowTest.cpp SimulatedLab.cpp
  LIBS traverse_filters traverse_spatial traverse_sim traverse_cloudio)

# Tools > Planes… on the simulated lab-13m (rows = engine/segment's, wall distances = truth).
traverse_gui_test(planes TARGET gui_planes_tests
  SOURCES PlanesWindowTest.cpp SimulatedLab.cpp LIBS traverse_segment traverse_sim traverse_cloudio)

# Tools > Compare… on the simulated lab-13m and copies at a known offset (5 cm) and shift.
traverse_gui_test(compare TARGET gui_compare_tests
  SOURCES CompareWindowTest.cpp SimulatedLab.cpp
  LIBS traverse_compare traverse_filters traverse_sim traverse_cloudio)

# Tools > Changes…: a change folder (changes.json, changes.ply of a detectChanges run on two
# epochs of the simulated lab) as rows and coloured boxes.
traverse_gui_test(changes TARGET gui_changes_tests
  SOURCES ChangesWindowTest.cpp SimulatedLab.cpp LIBS traverse_changes traverse_sim traverse_cloudio)

# An indexed cloud (EPT of the simulated lab-13m): picks equal the whole cloud's, the point
# budget coarse to fine, damaged tiles.
traverse_gui_test(octree TARGET gui_octree_tests
  SOURCES OctreeWindowTest.cpp SimulatedLab.cpp LIBS traverse_octree traverse_sim traverse_cloudio)

# File > Export Model… on the simulated lab-13m: the plan is the engine's, the IFC passes our
# check, the GLB reads back through assimp, the print is closed; bad input and Cancel.
traverse_gui_test(export TARGET gui_export_tests
  SOURCES ExportModelWindowTest.cpp SimulatedLab.cpp
  LIBS traverse_bim traverse_mesh traverse_sim traverse_cloudio)
# Tools > Floor Plan… on the plan Export Model… kept of the simulated lab-13m: the view holds
# the plan, edits equal the engine's, undo gives the plan.json text back, save and reload.
# Measured 3.4-10.4 s (the plan extracted from the reference included); TIMEOUT as above.
traverse_gui_test(plan_view TARGET gui_plan_view_tests
  SOURCES PlanViewWindowTest.cpp SimulatedLab.cpp
  LIBS traverse_bim traverse_sim traverse_cloudio)
# Acquire > Acquire Workspace… against the VLP-16 emulator on 127.0.0.1 (a simulated
# corridor-55m walk at real rate): connect, live view, record ~10 s with a marker, stop,
# "Process this recording"; the emulator stopped mid-recording; the window closed while
# recording; bad input. It streams in real time: measured 26-29 s, the 300 s timeout a hang
# guard.
traverse_gui_test(acquire TARGET gui_acquire_tests
  SOURCES AcquireWindowTest.cpp
  LIBS traverse_devices traverse_sim traverse_slam traverse_bag)
# Alone, like the devices tests: it times a silence against the 2 s bound at real rate.
set_tests_properties(gui.acquire PROPERTIES RUN_SERIAL TRUE)

# Acquire > Connect to Emulated Rig (the walk simulated, the emulator in the window's
# process), pause / resume, disk minutes, the reminder. Real rate: ~30-40 s expected.
traverse_gui_test(acquire_rig TARGET gui_acquire_rig_tests
  SOURCES AcquireRigTest.cpp
  LIBS traverse_devices traverse_bag traverse_messages)
set_tests_properties(gui.acquire_rig PROPERTIES RUN_SERIAL TRUE)

# Projects (save, reopen in a fresh window, refused files, unsaved changes) and settings.
traverse_gui_test(project TARGET gui_project_tests SOURCES ProjectWindowTest.cpp)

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
