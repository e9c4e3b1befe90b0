# engine/mesh: named triangle meshes, written and read through assimp (MeshFile.cpp) and made
# watertight for printing with CGAL's alpha wrapping (Watertight.cpp, the one CGAL unit).
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
traverse_engine_module(traverse_mesh
  SOURCES
    TriangleMesh.cpp
    MeshFile.cpp
    Watertight.cpp
  DEPS traverse_core
  PRIVATE_DEPS assimp::assimp CGAL::CGAL)
