# bench_gui_view: the 3-D view's frame time with 1, 10 and 30 M points (full and level of
# detail). Needs an X display (xvfb-run -a -s "-screen 0 1600x1000x24" bench_gui_view).
if(NOT TARGET traverse_window)
  return()
endif()
add_executable(bench_gui_view ViewBench.cpp)
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
target_link_libraries(bench_gui_view PRIVATE traverse_window Qt5::Test)
traverse_warnings(bench_gui_view)
