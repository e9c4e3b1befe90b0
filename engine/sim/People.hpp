#pragma once
// Moving people (Scene::people) at a given time, and rays against their bodies.
//
// Time: seconds since the recording's first pose (Crowd::timeOrigin maps ROS time to it).
// A body is an upright elliptic cylinder (Person::width x depth x height) standing on the
// floor, its depth axis along the current walking direction; its top is closed, its bottom
// is the floor. Cheap and analytic: the handful of people are intersected ray by ray and the
// nearer of that and the static scene's hit wins (RayCaster), so the static BVH is never
// rebuilt. Thread-safe (const, no state).
#include <Eigen/Core>
#include <vector>

#include "sim/Scene.hpp"

namespace traverse::sim {

struct PersonPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // body axis in the floor plane [m]
  Eigen::Vector2d heading = Eigen::Vector2d::UnitX();  // unit walking direction
};

// Where `person` is `t` seconds after the recording's first pose (t may be negative).
PersonPose personPose(const Person& person, double t);

// The walked length of one period of the person's motion: the path (closed when looping) and
// for back-and-forth the way back too [m].
double personPeriodLength(const Person& person);

struct PersonHit {
  float distance = -1.0f;  // [m] along the ray; < 0: no person within range
  int person = -1;         // index into Crowd::people
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit outward normal
  bool hit() const { return distance >= 0.0f; }
};

struct Crowd {
  std::vector<Person> people;
  double floorZ = 0.0;      // [m] the bodies stand on it
  double timeOrigin = 0.0;  // [s] ROS time of the recording's first pose

  bool empty() const { return people.empty(); }
  // The nearest body the ray from `origin` along unit `direction` enters within
  // [minRange, maxRange], every person placed at ROS time `rosTime`. A ray starting inside a
  // body does not see that body.
  PersonHit intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                      float minRange, float maxRange, double rosTime) const;
  // True when the world point `p` [m] lies inside (or within `margin` of) a body at `rosTime`.
  bool inside(const Eigen::Vector3d& p, double rosTime, double margin = 0.0) const;
};

}  // namespace traverse::sim
