# Interop with Debian's python3-rosbag (/usr/bin/python3): bags written by rosbag are read
# by Traverse and vice versa; `rosbag info` text matches formatBagInfo.
find_package(ZLIB REQUIRED)
add_executable(bag_interop_tool BagInteropTool.cpp)
target_link_libraries(bag_interop_tool PRIVATE traverse_bag traverse_messages ZLIB::ZLIB)
traverse_warnings(bag_interop_tool)

set(driver ${CMAKE_CURRENT_SOURCE_DIR}/interop_driver.py)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
function(bag_interop name)
  add_test(NAME interop.bag.${name}
           COMMAND /usr/bin/python3 ${driver} ${name} $<TARGET_FILE:bag_interop_tool> ${work}/${name}
                   ${ARGN})
  set_tests_properties(interop.bag.${name} PROPERTIES LABELS interop TIMEOUT 300
                       ENVIRONMENT "TZ=UTC")
endfunction()
bag_interop(rosbag_writes_traverse_reads)
bag_interop(traverse_writes_rosbag_reads)
bag_interop(info_matches_rosbag ${TRAVERSE_SHARED_DATA}/rosbag)
bag_interop(reindex_truncated ${TRAVERSE_SHARED_DATA}/rosbag/psenscan_laserscan_pilz.bag)
bag_interop(definitions_match_genpy)

# IFC++ (libifcplusplus-dev) reads our IFC files back in tests/engine/bim; built when found.
find_library(IFCPP_LIBRARY IfcPlusPlus PATHS /usr/lib/ifcplusplus)
if(IFCPP_LIBRARY)
  add_executable(ifcpp_counts IfcppCounts.cpp)
  target_link_libraries(ifcpp_counts PRIVATE ${IFCPP_LIBRARY})
  get_filename_component(ifcpp_dir ${IFCPP_LIBRARY} DIRECTORY)
  set_target_properties(ifcpp_counts PROPERTIES BUILD_RPATH ${ifcpp_dir})
endif()
foreach(t ifc_tests bim_tests)
  if(TARGET ifcpp_counts AND TARGET ${t})
    target_compile_definitions(${t} PRIVATE IFCPP_COUNTS="$<TARGET_FILE:ifcpp_counts>")
    add_dependencies(${t} ifcpp_counts)
  endif()
endforeach()
