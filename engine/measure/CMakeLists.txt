# engine/measure: sections, wall lines, distances, snapping, the measurement list and the
# section exporters (SVG, DXF, PLY). nlohmann-json stays private (JSON is passed as text).
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_measure
  SOURCES
    Section.cpp
    WallLines.cpp
    Distances.cpp
    PointSnapper.cpp
    Measurements.cpp
    MeasurementsJson.cpp
    SectionExport.cpp
  DEPS traverse_core traverse_cloudio
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
