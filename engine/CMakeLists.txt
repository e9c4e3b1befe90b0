# engine/: the Qt-free core. One target per module; modules list their sources explicitly.
function(traverse_engine_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${M_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/engine)
  target_link_libraries(${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  traverse_warnings(${name})
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sensors)
add_subdirectory(sim)
add_subdirectory(measure)
