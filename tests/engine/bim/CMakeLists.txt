find_package(nlohmann_json 3 REQUIRED)
traverse_add_test(bim_tests
  SOURCES FloorPlanTest.cpp PlanTruth.cpp ModelChecks.cpp MeshChecks.cpp
  LIBS traverse_bim traverse_slam traverse_sim traverse_cloudio nlohmann_json::nlohmann_json
  LABELS bim slam interop)
traverse_add_test(ifc_tests
  SOURCES IfcTest.cpp PlanEditIfcTest.cpp IfcModelTest.cpp ModelChecks.cpp MeshChecks.cpp ScenePlans.cpp
  LIBS traverse_bim traverse_sim traverse_cli
  LABELS bim interop)
# The plan as SVG, meshes (assimp's importer reads them back) and a 3-D print (CGAL checks it).
# Plan edits (bim/PlanEdit) on the lab as drawn.
traverse_add_test(plan_export_tests
  SOURCES PlanSvgTest.cpp PlanModelTest.cpp PlanEditTest.cpp MeshChecks.cpp ScenePlans.cpp
  LIBS traverse_bim traverse_mesh traverse_sim traverse_cli
  LABELS bim interop)
target_include_directories(ifc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
target_include_directories(bim_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/interop)
