# Dependencies point inward only: gui -> devices -> engine. engine/ includes no Qt and no VTK.
# The check runs at configure time over the engine sources and fails the configure on a
# violation, so nobody can land an include that breaks the layering.
function(traverse_check_layering)
  file(GLOB_RECURSE engine_files "${CMAKE_SOURCE_DIR}/engine/*.hpp" "${CMAKE_SOURCE_DIR}/engine/*.cpp")
  foreach(f IN LISTS engine_files)
    file(STRINGS "${f}" bad REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](Q[A-Za-z]+|vtk[A-Za-z0-9]+|devices/|gui/)")
    if(bad)
      message(FATAL_ERROR "Layering violation in ${f}: engine/ must not include Qt, VTK, devices or gui: ${bad}")
    endif()
  endforeach()
  file(GLOB_RECURSE device_files "${CMAKE_SOURCE_DIR}/devices/*.hpp" "${CMAKE_SOURCE_DIR}/devices/*.cpp")
  foreach(f IN LISTS device_files)
    file(STRINGS "${f}" bad REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](gui/|vtk[A-Za-z0-9]+|QtWidgets|QWidget)")
    if(bad)
      message(FATAL_ERROR "Layering violation in ${f}: devices/ must not include gui or widgets: ${bad}")
    endif()
  endforeach()
endfunction()
