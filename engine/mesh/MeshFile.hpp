#pragma once
// Named triangle meshes written and read through assimp (its exporter and importer stay in
// MeshFile.cpp). The format is the path's extension:
//   .obj   Wavefront OBJ, one object per mesh, its name ("Wall 3"), no .mtl
//   .gltf  glTF 2.0 JSON + PATH-stem.bin beside it; .glb  binary glTF 2.0. One node and one
//          mesh per mesh, both named; the root node turns our z up into glTF's y up
//   .stl   binary STL, .ply  binary PLY: one mesh holding all (these formats keep no names)
// Coordinates are written as 32-bit floats: keep them local (a plan's frame, a print's
// millimetres), not georeferenced. .obj, .glb, .stl and .ply are written atomically
// (core/AtomicFile); .gltf through assimp's own file output (two files).
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"

namespace traverse::mesh {

enum class MeshFormat { Obj, Gltf, Glb, Stl, Ply, Unknown };
MeshFormat meshFormatFromPath(const std::string& path);
const char* meshFormatName(MeshFormat f);  // "OBJ", "glTF", "GLB", "STL", "PLY"

// Writes the meshes into one file of the path's format; an Invalid error for an unknown
// extension or no triangle at all, an Io error when the file cannot be written.
Status writeMeshes(const std::string& path, const std::vector<TriangleMesh>& meshes);

// A design model (the simulator's `--model`, as-built's DESIGN): an IFC file through
// readIfc (IfcModel.hpp: one mesh per building element, openings cut, in metres by the file's
// own unit) or readMeshes of an OBJ, glTF, GLB, STL or PLY file, the meshes without a
// triangle left out; each vertex times `scale` (model units to metres; an IFC's unit is
// applied before). Invalid for another extension or when no triangle is left, Format for a
// file assimp or IFC++ cannot read. `warnings`: the reader's, one sentence each (an IFC
// element IFC++ could not mesh or whose solid is open).
struct DesignModel {
  std::vector<TriangleMesh> meshes;
  std::vector<std::string> warnings;
};
Result<DesignModel> readDesignModel(const std::string& path, double scale = 1.0);

// readDesignModel's meshes.
Result<std::vector<TriangleMesh>> readModel(const std::string& path, double scale = 1.0);

// One sentence when a model meant in metres looks like millimetres (its box is wider than
// 500 along an axis: a building's interior rarely is), naming `what` and the flag `fix` that
// scales it; empty otherwise.
std::string metreWarning(const Eigen::AlignedBox3d& box, const std::string& what,
                         const std::string& fix);

// The meshes of a file as assimp's importer reads it (any format it knows), each with its
// node's transform applied (glTF's y up turned back into z up) and its node's or mesh's
// name. Vertices are as the file shares them: weld before checking edges.
Result<std::vector<TriangleMesh>> readMeshes(const std::string& path);

}  // namespace traverse::mesh
