# engine/io: recordings (ROS bag v2.0, rosbag2 sqlite3 and MCAP, pcap through sensors) and
# point-cloud files. Each part is its own target; traverse_io gathers them and adds file-kind
# detection.
foreach(part messages bag cloud rosbag2 mcap recording)
  add_subdirectory(${part})
endforeach()

traverse_engine_module(traverse_io
  SOURCES FileKind.cpp
  DEPS traverse_core traverse_messages traverse_bag traverse_cloudio traverse_rosbag2 traverse_mcap
       traverse_recording)
