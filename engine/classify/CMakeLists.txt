# engine/classify: learned semantic labels (issue 13, seed 002 Table 1): geometric features
# and a random forest from CGAL's Classification package (internal/Forest.cpp, the one CGAL
# unit), trained on labelled clouds, saved as a model file, applied per point.
find_package(CGAL REQUIRED)
traverse_engine_module(traverse_classify
  SOURCES
    Classes.cpp
    Classifier.cpp
    internal/Forest.cpp
  DEPS traverse_core
  PRIVATE_DEPS CGAL::CGAL)
# Eigen's solver for the neighbourhoods' covariances: CGAL's fallback Jacobi sweep gives
# wall normals tilted by tens of degrees (mean verticality 0.45 on lab-13m's walls).
target_compile_definitions(traverse_classify PRIVATE CGAL_EIGEN3_ENABLED)
