# engine/compare: cloud-to-cloud distances (nearest, local plane, local quadric) with the
# seed 000 statistics, registration (plane-based coarse alignment, point-to-plane ICP) and
# M3C2, and stats.json. Eigen, nlohmann (private), the spatial core and plane extraction only.
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_compare
  SOURCES
    Distances.cpp
    CompareJson.cpp
    DistanceStats.cpp
    Registration.cpp
    CoarseAlignment.cpp
    M3c2.cpp
    internal/Nearest.cpp
    internal/Sampling.cpp
  DEPS traverse_core traverse_spatial
  PRIVATE_DEPS traverse_segment nlohmann_json::nlohmann_json)
