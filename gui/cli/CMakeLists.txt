# The headless command line. Qt-free: it links the engine and devices/ (POSIX sockets).
add_library(traverse_cli STATIC
  Args.cpp
  AsbuiltCommand.cpp
  BagCommand.cpp
  ClassifyCommand.cpp
  CompareCommand.cpp
  ChangesCommand.cpp
  Cli.cpp
  ConvertCommand.cpp
  EmulateCommand.cpp
  ExportCommand.cpp
  FilterCommand.cpp
  FloorplanCommand.cpp
  IndexCommand.cpp
  InputCloud.cpp
  LabelsCommand.cpp
  InfoCommand.cpp
  MeshCommand.cpp
  PlanesCommand.cpp
  RecordCommand.cpp
  SectionCommand.cpp
  SimulateCommand.cpp
  SlamCommand.cpp)
target_include_directories(traverse_cli PUBLIC ${CMAKE_SOURCE_DIR}/gui)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(traverse_cli PUBLIC traverse_io traverse_recording traverse_sensors traverse_sim traverse_slam traverse_measure
  traverse_filters traverse_segment traverse_labels traverse_classify traverse_compare traverse_bim traverse_mesh traverse_asbuilt traverse_changes traverse_octree traverse_devices PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(traverse_cli PRIVATE TRAVERSE_VERSION="${PROJECT_VERSION}")
traverse_warnings(traverse_cli)
