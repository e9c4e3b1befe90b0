# bench_gui_view: the 3-D view's frame time with 1, 10 and 30 M points (full and level of
# detail), and with --ept a generated building as an EPT index beside the whole cloud.
# Needs an X display (xvfb-run -a -s "-screen 0 1600x1000x24" bench_gui_view).
if(NOT TARGET traverse_window)
  return()
endif()
add_executable(bench_gui_view ViewBench.cpp EptViewBench.cpp)
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
find_package(VTK 9.1 REQUIRED COMPONENTS RenderingCore)
target_include_directories(bench_gui_view PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine/octree)
target_link_libraries(bench_gui_view PRIVATE traverse_window traverse_octree traverse_cloudio
  Qt5::Test ${VTK_LIBRARIES})
traverse_warnings(bench_gui_view)
