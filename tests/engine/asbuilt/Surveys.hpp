#pragma once
// Shared by the model-simulation and as-built tests: lab-13m's plan as an OBJ design model,
// and a survey of a model: VLP-16 sweeps put into the world with the true trajectory (the
// rig's own range noise, 1.5 cm 1-sigma, no SLAM error).
#include <string>
#include <vector>

#include "bim/FloorPlan.hpp"
#include "core/PointCloud.hpp"
#include "mesh/TriangleMesh.hpp"
#include "sim/Simulator.hpp"

namespace traverse::test {

// lab-13m as drawn (ScenePlans.hpp), with wall `wall` moved `shift` metres along its normal
// (left of start -> end) when shift != 0, written as OBJ to `path` (unless empty); returns its
// meshes.
std::vector<mesh::TriangleMesh> labModel(const std::string& path, int wall = 0, double shift = 0.0);

// The backpack rig without cameras for `duration` seconds along lab-13m's path.
sim::SimulationSettings quickSettings(double duration);

// Every `stride`-th sweep of the session in the world frame (true pose at each firing).
PointCloud worldSweeps(const sim::Session& session, std::size_t stride);

}  // namespace traverse::test
