#pragma once
// Beams through glass: a pane (glass wall or window) is a thin box, so a beam that passes
// through it must skip the pane's own back face too. Used by the 2D scanners and the
// pan-tilt scanner; thread-safe as RayCaster::cast.
#include "sim/RayCaster.hpp"

namespace traverse::sim {

inline bool isPaneSurface(SurfaceClass c) {
  return c == SurfaceClass::Glass || c == SurfaceClass::Window;
}

// The first surface that is no pane along `ray` beyond `distance` [m] (the pane just hit,
// its back face and any further panes are passed); the hit's distance is from the ray's
// origin. No hit within ray.maxRange: distance < 0.
inline Hit castPastPanes(const RayCaster& caster, const Ray& ray, float distance) {
  for (int hop = 0; hop < 8; ++hop) {
    Ray next = ray;
    next.origin = ray.origin + ray.direction * distance;
    next.minRange = 0.002f;
    next.maxRange = ray.maxRange - distance;
    if (next.maxRange <= next.minRange) break;
    Hit h = caster.cast(next);
    if (!h.hit()) break;
    distance += h.distance;
    if (!isPaneSurface(caster.surfaceOf(h))) {
      h.distance = distance;
      return h;
    }
  }
  return Hit{};
}

}  // namespace traverse::sim
