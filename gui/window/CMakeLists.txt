# gui/window: the Qt 5.15 / VTK 9.1 main window (`traverse` with no subcommand).
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Concurrent)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel GUISupportQt RenderingAnnotation RenderingCore RenderingOpenGL2 InteractionStyle)

add_library(traverse_window STATIC
  BackgroundJob.cpp
  CloudLoader.cpp
  CloudView.cpp
  CloudViewOctree.cpp
  CloudViewPick.cpp
  ColourRange.cpp
  ViewOverlay.cpp
  JobControls.cpp
  LayerChooser.cpp
  LayersDock.cpp
  RecentFiles.cpp
  MainWindow.cpp
  Window.cpp
  window.qrc
  acquire/AcquireDock.cpp
  acquire/AcquireFeature.cpp
  acquire/AcquireSession.cpp
  acquire/EmulatedRig.cpp
  acquire/LiveScan.cpp
  bim/ExportModelDialog.cpp
  bim/ExportModelFeature.cpp
  bim/ModelOverlay.cpp
  bim/PlanDock.cpp
  bim/PlanFeature.cpp
  bim/PlanView.cpp
  changes/ChangeBoxes.cpp
  changes/ChangesDock.cpp
  changes/ChangesFeature.cpp
  compare/CompareDock.cpp
  compare/CompareFeature.cpp
  compare/HistogramChart.cpp
  filters/FilterDialog.cpp
  filters/FilterFeature.cpp
  measure/MeasureFeature.cpp
  measure/MeasureTool.cpp
  measure/MeasurementStore.cpp
  measure/MeasurementsDock.cpp
  measure/SectionDialog.cpp
  measure/SectionDock.cpp
  measure/SectionRunner.cpp
  measure/SectionView.cpp
  octree/OctreeLayer.cpp
  octree/PointBudgetMenu.cpp
  octree/PointSplat.cpp
  octree/SplatProp.cpp
  octree/TileLoader.cpp
  planes/PlaneHighlight.cpp
  planes/PlanesDock.cpp
  planes/PlanesFeature.cpp
  project/ProjectFeature.cpp
  project/ViewStateIO.cpp
  project/WindowSettings.cpp
  slam/ImagePairDock.cpp
  slam/PoseHighlight.cpp
  slam/PoseTreeDock.cpp
  slam/SlamDialog.cpp
  slam/SlamReportText.cpp
  slam/SlamResult.cpp
  slam/SlamResultLoader.cpp
  slam/SlamRunner.cpp
  slam/SlamWorkspace.cpp
  slam/TrajectoryActor.cpp)
set_target_properties(traverse_window PROPERTIES AUTOMOC ON AUTORCC ON)
# Includes are rooted at gui/ ("window/Window.hpp") like the engine's are at engine/.
target_include_directories(traverse_window PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(traverse_window
  PUBLIC Qt5::Widgets traverse_core traverse_cloudio traverse_bag traverse_measure
    traverse_project traverse_segment traverse_compare traverse_changes traverse_octree
    traverse_devices
  PRIVATE Qt5::Concurrent traverse_io traverse_filters traverse_slam traverse_recording traverse_rosbag2 traverse_sensors traverse_sim
    traverse_bim
    ${VTK_LIBRARIES})
target_compile_definitions(traverse_window PRIVATE TRAVERSE_VERSION="${PROJECT_VERSION}")
traverse_warnings(traverse_window)
vtk_module_autoinit(TARGETS traverse_window MODULES ${VTK_LIBRARIES})
