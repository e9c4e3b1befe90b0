# engine/asbuilt: design versus as-built (issue 14 item 6): every survey point's signed
# distance to the nearest design triangle and its element (an AABB tree: CGAL in
# DesignIndex.cpp only), per-element offsets along the design normal, CSV and JSON.
# Registration onto the design is engine/compare's.
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_asbuilt
  SOURCES
    DesignIndex.cpp
    Deviations.cpp
    DeviationReport.cpp
  DEPS traverse_core traverse_mesh traverse_compare
  PRIVATE_DEPS CGAL::CGAL nlohmann_json::nlohmann_json)
