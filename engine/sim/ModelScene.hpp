#pragma once
// A design model as a scene (issue 14 item 7): `traverse simulate --model FILE` surveys the
// triangles of any model mesh::readDesignModel reads (IFC, OBJ, glTF, GLB, STL, PLY) with the same rigs,
// walks and outputs as a built-in scene. Every triangle becomes one two-sided face of the
// scene's surfaces (SceneMesh.hpp), labelled by its element's name (door, window, column or
// pillar, glass, furniture) or else by its normal: facing up floor, facing down ceiling,
// otherwise wall. An IFC's elements are named by mesh::readIfc (IfcModel.hpp) for this.
//
// Units: the model is taken in metres times `scale`; a model wider than 500 m along an axis
// gets a warning that it looks like millimetres (mesh::metreWarning).
// Floor: the top of the lowest large up-facing surface (the lowest 1 cm level holding at
// least 30 % of the largest level's up-facing area), unless `floorZ` is given.
// Walk: `path` names a built-in scene or a path .json (sim::loadScenePath: the scene JSON's
// "path" and "stations" keys); empty: a straight walk along the model box's longer
// horizontal axis, through the middle of the other, from 10 % to 90 % of its length (the
// rig sets the sensor's height above the floor). A walk leaving the model's box is warned.
//
// Deterministic; linear in the triangles (the floor search sorts them: O(n log n)).
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"
#include "sim/Scene.hpp"

namespace traverse::sim {

struct ModelSceneSettings {
  double scale = 1.0;  // > 0, model units to metres (0.001 for a model in millimetres)
  std::string path;    // the walk: a built-in scene's name or a path .json; empty: default
  double floorZ = std::numeric_limits<double>::quiet_NaN();  // [m] floor top; NaN: found
};

struct ModelScene {
  Scene scene;                        // surfaces set, no walls; rigs: every simulated one
  std::vector<std::string> warnings;  // one sentence each (units, a walk outside the model)
  std::size_t elements = 0;           // the model's meshes with triangles
  std::size_t faces = 0;              // triangles kept (degenerate ones dropped)
  Eigen::AlignedBox3d bounds;         // [m]
  bool defaultPath = false;           // the walk is the default straight one
};

// The scene of a model file (mesh::readDesignModel's errors, or the path's; its warnings first).
Result<ModelScene> loadModelScene(const std::string& file, const ModelSceneSettings& settings = {});

// The scene of meshes already read (in metres; settings.scale is not applied again).
Result<ModelScene> modelScene(const std::vector<mesh::TriangleMesh>& meshes,
                              const std::string& name, const ModelSceneSettings& settings = {});

// The surface class of a model triangle of element `name` with unit normal `normal`.
SurfaceClass modelSurface(const std::string& name, const Eigen::Vector3d& normal);

}  // namespace traverse::sim
