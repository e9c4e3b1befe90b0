# engine/filters: point-cloud filters (range, box, voxel, statistical and radius outliers, MLS,
# spacing and random subsampling; reflection ghosts). Eigen and the spatial core only.
traverse_engine_module(traverse_filters
  SOURCES
    CloudFilters.cpp
    Normals.cpp
    Reflections.cpp
    SweepImages.cpp
  DEPS traverse_core traverse_spatial)
