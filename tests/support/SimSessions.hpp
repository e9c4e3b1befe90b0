#pragma once
// Simulated sessions shared by the tests that read them, made once per simulator build and
// settings. A session lives in <build>/tests/work/sessions/<scene>-<key>: the key hashes the
// bytes of the libraries the simulator is made of (so any change to the simulator, its
// sensor models or its writers makes new sessions) and sim::settingsJson(settings) (so two
// tests asking for different settings never share one). Nothing outside the build tree is
// written. Safe when several test processes ask for the same session at once: each builds
// into its own folder and the first to finish renames it into place.
#include <string>

#include "sim/Simulator.hpp"

namespace traverse::test {

// The folder of the session (recording.bag, trajectory_gt.tum, truth.json, ...). A failed
// simulation is reported with ADD_FAILURE and returns the (incomplete) folder.
std::string simulatedSession(const std::string& scene, const sim::SimulationSettings& settings);

// The hash of the simulator's libraries (hex), part of every key.
const std::string& simulatorBuildId();

}  // namespace traverse::test
