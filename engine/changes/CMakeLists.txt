# engine/changes: change detection between two survey epochs (issue 13 item 5, seed 002):
# epoch B registered to epoch A on the stable structure, occupancy against free space seen
# by each epoch's rays, clusters classed added / removed / moved / unobserved.
# Eigen, nlohmann (private) and the engine core, spatial, cloud I/O and slam (its ICP).
find_package(nlohmann_json 3 REQUIRED)
traverse_engine_module(traverse_changes
  SOURCES
    Epoch.cpp
    Registration.cpp
    Changes.cpp
    ChangesJson.cpp
  DEPS traverse_core traverse_spatial traverse_cloudio
  PRIVATE_DEPS traverse_slam nlohmann_json::nlohmann_json)
