#pragma once
// Built-in scene JSON texts, compiled from resources/scenes/*.json by
// engine/sim/EmbedScenes.cmake (the generated EmbeddedScenes.cpp lives in the build tree).
#include <vector>

namespace traverse::sim::detail {

struct EmbeddedScene {
  const char* name;  // file name without ".json"
  const char* json;
};

const std::vector<EmbeddedScene>& embeddedScenes();

}  // namespace traverse::sim::detail
