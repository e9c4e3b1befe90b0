# engine/mesh: named triangle meshes, written and read through assimp (MeshFile.cpp), IFC
# design models read through IFC++ (IfcModel.cpp), made watertight for printing with CGAL's
# alpha wrapping (Watertight.cpp), and clouds meshed by CGAL's advancing front
# reconstruction (internal/Reconstruct.cpp): the two CGAL units.
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
# IFC++ (libifcplusplus-dev, installer/packages.txt) ships no CMake config. Its runtime
# package puts the two libraries in /usr/lib/ifcplusplus with symlinks in /usr/lib (found
# first, and on the loader's default path: the binaries need no RUNPATH); the folder itself
# is the fallback, which CMake then writes into the build tree's RUNPATH.
find_library(IFCPP_LIBRARY IfcPlusPlus PATHS /usr/lib/ifcplusplus REQUIRED)
find_library(IFCPP_CARVE_LIBRARY carve PATHS /usr/lib/ifcplusplus REQUIRED)
traverse_engine_module(traverse_mesh
  SOURCES
    TriangleMesh.cpp
    MeshFile.cpp
    IfcModel.cpp
    Watertight.cpp
    CloudMesh.cpp
    internal/Reconstruct.cpp
  DEPS traverse_core traverse_filters
  PRIVATE_DEPS assimp::assimp CGAL::CGAL ${IFCPP_LIBRARY} ${IFCPP_CARVE_LIBRARY})
