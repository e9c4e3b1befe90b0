# ROS bag v2.0 parser fuzz target; seeds are the small real bags (the replay stays fast).
traverse_add_fuzzer(bag
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/bag_fuzz.cpp
  LIBS traverse_bag traverse_messages
  SEEDS ${TRAVERSE_SHARED_DATA}/rosbag/imu_stationary_serpent.bag
        ${TRAVERSE_SHARED_DATA}/rosbag/turtlesim_lz4_rosbagjs.bag)
