# A cloud meshed (advancing front reconstruction, decimation) against the scene it was
# simulated from; the `traverse mesh` command.
traverse_add_test(mesh_tests
  SOURCES CloudMeshTest.cpp
  LIBS traverse_mesh traverse_cli traverse_cloudio
  LABELS mesh)
