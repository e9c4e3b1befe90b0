# engine/spatial: the spatial core every cloud operation shares (voxel key, neighbour grid,
# plane fit). Eigen only.
traverse_engine_module(traverse_spatial
  SOURCES
    PlaneFit.cpp
    PointGrid.cpp
    RadixSort.cpp
  DEPS Eigen3::Eigen)
