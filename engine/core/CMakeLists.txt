traverse_engine_module(traverse_core
  SOURCES
    PointCloud.cpp
    Progress.cpp
    Trajectory.cpp
  DEPS Eigen3::Eigen Threads::Threads)
