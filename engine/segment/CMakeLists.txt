# engine/segment: plane extraction with classes (clustering and labels next), planes.json and
# plane-to-plane distances. Eigen, nlohmann (private) and the spatial core only.
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_segment
  SOURCES
    Planes.cpp
    PlanePair.cpp
    PlanesJson.cpp
    internal/PlanePieces.cpp
  DEPS traverse_core traverse_spatial
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
