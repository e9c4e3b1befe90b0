# engine/sim: simulated surveys with ground truth (scenes, sensor models, walks, outputs).
# Ray casting uses Embree 3 (Debian libembree-dev), scene JSON nlohmann-json, camera images
# OpenCV; all stay private. The built-in scenes in resources/scenes/*.json are compiled in;
# design models (ModelScene.cpp, simulate --model) are read through engine/mesh.
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

set(traverse_scene_files
  ${CMAKE_SOURCE_DIR}/resources/scenes/corridor-55m.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/hall-glass.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/corridor-room.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/corridor-110m.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/lab-13m.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/corridor-37m.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/flat-4-rooms.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/construction-site.json
  ${CMAKE_SOURCE_DIR}/resources/scenes/seminar-epochs.json)
set(traverse_embedded_scenes ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedScenes.cpp)
add_custom_command(
  OUTPUT ${traverse_embedded_scenes}
  COMMAND ${CMAKE_COMMAND} -DOUT=${traverse_embedded_scenes}
          "-DSCENES=${traverse_scene_files}" -P ${CMAKE_CURRENT_SOURCE_DIR}/EmbedScenes.cmake
  DEPENDS ${traverse_scene_files} ${CMAKE_CURRENT_SOURCE_DIR}/EmbedScenes.cmake
  COMMENT "Embedding the built-in scenes"
  VERBATIM)

traverse_engine_module(traverse_sim
  SOURCES
    Scene.cpp
    SceneMesh.cpp
    RayCaster.cpp
    People.cpp
    Vlp16Model.cpp
    VelodynePackets.cpp
    WalkingMotion.cpp
    ImuModel.cpp
    LossEvents.cpp
    CameraModel.cpp
    RoverRig.cpp
    HokuyoRig.cpp
    PanTiltRig.cpp
    ReferenceCloud.cpp
    Truth.cpp
    Simulator.cpp
    SettingsJson.cpp
    ModelScene.cpp
    ${traverse_embedded_scenes}
  DEPS traverse_core traverse_messages traverse_mesh
  PRIVATE_DEPS traverse_bag traverse_cloudio traverse_sensors embree nlohmann_json::nlohmann_json
    opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
