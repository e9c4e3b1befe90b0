#pragma once
// Every field of SimulationSettings as one JSON object: what a session was simulated with.
// Written beside a simulated recording (simulation.json) so it can be repeated, and used as
// the key of the tests' cache of simulated sessions. Deterministic text (fixed key order,
// 17 significant digits).
#include <string>

#include "sim/Simulator.hpp"

namespace traverse::sim {

std::string settingsJson(const SimulationSettings& settings);

}  // namespace traverse::sim
