#pragma once
// Scoring a floor plan against a simulated scene (the scene JSON's walls, doors and windows,
// truth.json's named dimensions): the plan is moved into the truth frame first.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "bim/FloorPlan.hpp"
#include "sim/Scene.hpp"

namespace traverse::test {

// The plan moved by T (the SLAM result's frame -> the truth frame; only its yaw and
// translation matter for a levelled cloud).
bim::FloorPlan planInFrame(const bim::FloorPlan& plan, const Eigen::Isometry3d& T_truth_plan);

// A named dimension measured on the plan like a surveyor on the building: from `at` at
// `height` above the floor both ways along the horizontal `axis` to the first solid part of a
// wall (openings are holes at their heights) or a column; < 0 when a way hits nothing.
// The clear height at `at`: the storey's, or over a low wall there what is left above it.
double clearHeight(const bim::FloorPlan& plan, const Eigen::Vector2d& at);

double planDimension(const bim::FloorPlan& plan, const Eigen::Vector2d& at, double height,
                     const Eigen::Vector2d& axis);

struct OpeningScore {
  std::string what;          // "wall 3 door 0.9 m at 4.75 m"
  bool found = false;
  // A door whose closed leaf sits 1 cm behind the face the walk sees (the simulator sets
  // leaves back from the wall's -normal face): flush within the cloud's noise.
  bool flush = false;
  double dWidth = 0, dHeight = 0, dSill = 0;  // plan - truth [m]
  bool kindMatches = false;
};

struct PlanScore {
  std::vector<OpeningScore> openings;  // every opening of the scene
  std::size_t falseOpenings = 0;       // plan openings matching none of the scene
  std::vector<std::string> falseWhat;
  double worstThickness = 0;           // [m] |plan - scene| over walls with both faces seen
  std::size_t measuredWalls = 0;
};

// Matches the plan's openings and walls to the scene's (the plan in the truth frame).
PlanScore scorePlan(const bim::FloorPlan& plan, const sim::Scene& scene);

// The plan's room containing p, or nullptr.
const bim::Room* roomAt(const bim::FloorPlan& plan, const Eigen::Vector2d& p);

}  // namespace traverse::test
