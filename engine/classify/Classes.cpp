#include "classify/Classes.hpp"

namespace traverse::classify {

const char* className(std::uint16_t code) {
  switch (static_cast<SemanticClass>(code)) {
    case SemanticClass::Floor:
      return "floor";
    case SemanticClass::Ceiling:
      return "ceiling";
    case SemanticClass::Wall:
      return "wall";
    case SemanticClass::Column:
      return "column";
    case SemanticClass::Door:
      return "door";
    case SemanticClass::Window:
      return "window";
    case SemanticClass::Clutter:
      return "clutter";
    default:
      return "unknown";
  }
}

std::uint16_t classOfSurface(std::uint16_t surfaceClass) {
  // The simulator's SurfaceClass codes (sim/Scene.hpp); a test checks they still agree.
  switch (surfaceClass) {
    case 1:  // floor
    case 2:  // ceiling
    case 3:  // wall
    case 4:  // pillar: column
    case 5:  // door
    case 6:  // window
      return surfaceClass;
    case 7:  // glass wall
      return static_cast<std::uint16_t>(SemanticClass::Wall);
    case 8:  // furniture
    case 9:  // person
      return static_cast<std::uint16_t>(SemanticClass::Clutter);
    default:
      return 0;
  }
}

}  // namespace traverse::classify
