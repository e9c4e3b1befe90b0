# gui/: the `traverse` executable. Subcommands (gui/cli) run headless and never touch Qt
# widgets; with no subcommand the window (gui/window) opens.
add_subdirectory(cli)
if(TRAVERSE_BUILD_GUI)
  add_subdirectory(window)
endif()

add_executable(traverse app/main.cpp)
target_link_libraries(traverse PRIVATE traverse_cli)
if(TRAVERSE_BUILD_GUI)
  target_link_libraries(traverse PRIVATE traverse_window)
  target_compile_definitions(traverse PRIVATE TRAVERSE_WITH_GUI=1)
endif()
traverse_warnings(traverse)
install(TARGETS traverse RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
