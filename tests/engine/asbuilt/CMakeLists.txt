# Design models in the simulator (simulate --model) and design versus as-built (asbuilt),
# on lab-13m's plan exported as OBJ (ScenePlans.cpp of the bim tests).
traverse_add_test(asbuilt_tests
  SOURCES ModelSimulationTest.cpp AsbuiltTest.cpp IfcDesignTest.cpp Surveys.cpp
          ../bim/ScenePlans.cpp
  LIBS traverse_asbuilt traverse_bim traverse_mesh traverse_sim traverse_cloudio traverse_cli
  LABELS asbuilt sim bim)
target_include_directories(asbuilt_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/engine/bim)
