#pragma once
// plan.json: the floor plan as JSON (schema in docs/floorplan.md), written and read back.
#include <string>

#include "bim/FloorPlan.hpp"
#include "core/Result.hpp"

namespace traverse::bim {

// The plan's JSON text (metres, the cloud's world frame), with a trailing newline.
std::string planToJson(const FloorPlan& plan);

// A plan from JSON text; a Format error naming `where` and the first bad key.
Result<FloorPlan> planFromJson(const std::string& text, const std::string& where);

// Reads and parses a plan.json file.
Result<FloorPlan> readPlanFile(const std::string& path);

}  // namespace traverse::bim
