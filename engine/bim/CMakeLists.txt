# engine/bim: floor plans (walls, openings, rooms, columns) from a building's cloud, on the
# planes of engine/segment; the plan's JSON. Eigen, nlohmann and the engine core only.
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_bim
  SOURCES
    FloorPlan.cpp
    PlanJson.cpp
    IfcWriter.cpp
    PlanDxf.cpp
    IfcCheck.cpp
    internal/Step.cpp
    internal/Walls.cpp
    internal/Openings.cpp
    internal/Rooms.cpp
    internal/Columns.cpp
  DEPS traverse_core traverse_segment
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
