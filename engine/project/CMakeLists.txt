# engine/project: the project folder and its project.json (DESIGN §3). nlohmann-json stays
# private (parameters and reports are passed as JSON text).
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_project
  SOURCES
    Project.cpp
    ProjectJson.cpp
  DEPS traverse_core traverse_measure
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
