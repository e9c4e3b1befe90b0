# engine/segment: plane extraction with classes (clustering and labels next). Eigen and the
# spatial core only.
traverse_engine_module(traverse_segment
  SOURCES
    Planes.cpp
    internal/PlanePieces.cpp
  DEPS traverse_core traverse_spatial)
