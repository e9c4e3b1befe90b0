# engine/compare: cloud-to-cloud distances (nearest, local plane, local quadric) with the
# seed 000 statistics, registration (plane-based coarse alignment, point-to-plane ICP) and
# M3C2. Eigen, the spatial core and plane extraction only.
traverse_engine_module(traverse_compare
  SOURCES
    Distances.cpp
    DistanceStats.cpp
    Registration.cpp
    CoarseAlignment.cpp
    M3c2.cpp
    internal/Nearest.cpp
    internal/Sampling.cpp
  DEPS traverse_core traverse_spatial
  PRIVATE_DEPS traverse_segment)
