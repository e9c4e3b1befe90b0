traverse_engine_module(traverse_core
  SOURCES
    AtomicFile.cpp
    TextFile.cpp
    Parallel.cpp
    PointCloud.cpp
    Progress.cpp
    Trajectory.cpp
  DEPS Eigen3::Eigen Threads::Threads)
