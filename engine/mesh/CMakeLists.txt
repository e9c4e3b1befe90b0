# engine/mesh: named triangle meshes, written and read through assimp (MeshFile.cpp) and made
# watertight for printing with CGAL's alpha wrapping (Watertight.cpp), and clouds meshed by
# CGAL's advancing front reconstruction (internal/Reconstruct.cpp): the two CGAL units.
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
traverse_engine_module(traverse_mesh
  SOURCES
    TriangleMesh.cpp
    MeshFile.cpp
    Watertight.cpp
    CloudMesh.cpp
    internal/Reconstruct.cpp
  DEPS traverse_core traverse_filters
  PRIVATE_DEPS assimp::assimp CGAL::CGAL)
