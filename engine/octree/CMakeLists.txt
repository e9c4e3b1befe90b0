# engine/octree: the out-of-core octree on disk in Entwine Point Tile format (EPT 1.0.0,
# binary tiles, JSON hierarchy): the streaming builder behind `traverse index` and the reader
# (nodes, tiles, box/depth queries) behind `traverse info` and the viewer (docs/octree.md).
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_octree
  SOURCES
    EptBuilder.cpp
    EptFormat.cpp
    EptReader.cpp
    NodeSelection.cpp
    internal/Build.cpp
  DEPS traverse_core traverse_cloudio
  PRIVATE_DEPS traverse_spatial nlohmann_json::nlohmann_json)
