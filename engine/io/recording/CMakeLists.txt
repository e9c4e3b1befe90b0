# engine/io/recording: one reader over every recording kind (ROS 1 bag, rosbag2 sqlite3 or
# MCAP folder, MCAP file, VeloView pcap), and the writers of the ROS 2 kinds and pcap.
traverse_engine_module(traverse_recording
  SOURCES
    Recording.cpp
    RecordingExport.cpp
    RecordingInfoFormat.cpp
    RecordingClouds.cpp
  DEPS traverse_core traverse_messages
  PRIVATE_DEPS traverse_bag traverse_rosbag2 traverse_mcap traverse_sensors)
