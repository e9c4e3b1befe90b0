traverse_engine_module(traverse_messages
  SOURCES RosSerialization.cpp MessageDefinitions.cpp PointCloudConversion.cpp
  DEPS traverse_core Eigen3::Eigen)
