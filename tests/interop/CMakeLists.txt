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
