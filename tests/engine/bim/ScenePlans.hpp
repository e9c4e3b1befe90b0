#pragma once
// The simulated seed buildings as plans, as drawn: the scene JSON's walls, doors and windows
// (entrances are passages), its pillars as columns, and rooms from the scene's named
// dimensions, so every expected figure of a model or drawing made from them is known exactly.
#include <string>
#include <vector>

#include "bim/FloorPlan.hpp"

namespace traverse::test {

bim::Room rectangleRoom(const std::string& name, double x0, double y0, double x1, double y1,
                        double h);

// The scene's walls, openings and columns with these rooms (a failed load is a gtest failure
// and an empty plan).
bim::FloorPlan scenePlan(const std::string& scene, std::vector<bim::Room> rooms);

// scenePlan with the rooms the scene is drawn with: "lab-13m" (one), "flat-4-rooms" (five),
// "corridor-55m" (two; the corridor is no rectangle and left out).
bim::FloorPlan seedPlan(const std::string& scene);

}  // namespace traverse::test
