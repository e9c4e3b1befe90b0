# engine/bim: floor plans (walls, openings, rooms, columns) from a building's cloud, on the
# planes of engine/segment; the plan's JSON, IFC, DXF and SVG; its meshes and 3-D print on
# engine/mesh. Eigen, nlohmann and the engine core only (assimp and CGAL stay in engine/mesh).
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_bim
  SOURCES
    FloorPlan.cpp
    PlanJson.cpp
    PlanEdit.cpp
    IfcWriter.cpp
    PlanDxf.cpp
    IfcCheck.cpp
    PlanSvg.cpp
    PlanModel.cpp
    PlanExport.cpp
    internal/Step.cpp
    internal/Walls.cpp
    internal/Openings.cpp
    internal/Rooms.cpp
    internal/Columns.cpp
  DEPS traverse_core traverse_segment traverse_mesh
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
