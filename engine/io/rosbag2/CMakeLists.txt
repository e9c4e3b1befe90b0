# engine/io/rosbag2: ROS 2 bags (sqlite3 storage) and CDR message decoding.
find_package(SQLite3 REQUIRED)
traverse_engine_module(traverse_rosbag2
  SOURCES
    CdrReader.cpp
    CdrMessages.cpp
    CdrWriter.cpp
    Rosbag2Reader.cpp
    Rosbag2Info.cpp
    Rosbag2Writer.cpp
  DEPS traverse_core
  PRIVATE_DEPS SQLite::SQLite3)
