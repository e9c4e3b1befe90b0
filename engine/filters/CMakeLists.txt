# engine/filters: point-cloud filters (reflection ghosts; range, box, voxel, outliers, MLS
# next). Eigen and the spatial core only.
traverse_engine_module(traverse_filters
  SOURCES
    Reflections.cpp
  DEPS traverse_core traverse_spatial)
