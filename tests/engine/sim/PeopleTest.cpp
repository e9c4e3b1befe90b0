// Moving people: the scene schema, their walk, and the VLP-16 seeing them at each firing's
// own time (hall-glass, seed 000 case study 2) while the reference stays the empty building.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "sim/Simulator.hpp"

namespace traverse::sim {
namespace {

std::unique_ptr<Session> hallSession(bool people) {
  auto scene = loadScene("hall-glass");
  EXPECT_TRUE(scene.ok());
  SimulationSettings settings;
  settings.duration = 30.0;
  settings.seed = 3;
  settings.cameras.enabled = false;
  settings.people = people;
  auto session = Session::create(*scene, settings);
  EXPECT_TRUE(session.ok()) << session.error().message;
  return std::move(session.value());
}

// World position of point i of `sweep`, with the true pose at its own firing time.
Eigen::Vector3d worldPoint(const Session& s, const Sweep& sweep, std::size_t i) {
  const auto pose = s.groundTruth().at(sweep.startTime + sweep.cloud.time[i]);
  return pose->transform() * sweep.cloud.positions[i].cast<double>();
}

// Inside the hall's glass walls (x = 0 and y = 0 are glass): the person's mirror ghosts
// come back behind the panes, as the glass walls' ghosts do.
bool inHall(const Eigen::Vector3d& w) { return w.x() > 0.0 && w.y() > 0.0; }

// The first sweep whose start finds person `p` between `near` and `far` metres from the
// sensor, horizontally.
std::size_t sweepWithPersonAt(const Session& s, std::size_t p, double near, double far) {
  const auto& crowd = s.caster().people();
  for (std::size_t k = 0; k < s.sweepCount(); ++k) {
    const double t = s.settings().startTime + k * s.settings().lidar.sweepDuration();
    const auto sensor = s.groundTruth().at(t)->translation.head<2>();
    const double d = (personPose(crowd.people[p], t - crowd.timeOrigin).position - sensor).norm();
    if (d > near && d < far) return k;
  }
  return s.sweepCount();
}

// The body centre of person `p` at time `t0` [ROS s] that best fits the sweep's person
// points (each placed at its own firing time), searched along the walking direction.
double fittedAlongPath(const Session& s, const Sweep& sweep, std::size_t p, double t0) {
  const auto& crowd = s.caster().people();
  const Person& person = crowd.people[p];
  const auto truth = personPose(person, t0 - crowd.timeOrigin);
  double best = 0, bestCost = 1e300;
  for (double shift = -0.5; shift <= 0.5; shift += 0.002) {
    double cost = 0;
    for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
      if (sweep.surfaces[i] != SurfaceClass::Person) continue;
      const double t = sweep.startTime + sweep.cloud.time[i];
      const Eigen::Vector3d w = worldPoint(s, sweep, i);
      if (!inHall(w)) continue;
      // This person's points, not another's.
      if ((w.head<2>() - personPose(person, t - crowd.timeOrigin).position).norm() > 1.0) continue;
      const Eigen::Vector2d centre =
          truth.position + truth.heading * (shift + person.speed * (t - t0));
      const Eigen::Vector2d rel = w.head<2>() - centre;
      const Eigen::Vector2d n(-truth.heading.y(), truth.heading.x());
      const double au = 0.5 * person.depth, av = 0.5 * person.width;
      const double u = rel.dot(truth.heading), v = rel.dot(n);
      if (w.z() > crowd.floorZ + person.height - 0.01) continue;  // the head's top
      // Distance to the ellipse, to first order: f / |grad f| (metres).
      const double f = u * u / (au * au) + v * v / (av * av) - 1.0;
      const double g = 2.0 * std::hypot(u / (au * au), v / (av * av));
      cost += std::pow(f / g, 2);
    }
    if (cost < bestCost) {
      bestCost = cost;
      best = shift;
    }
  }
  return (truth.position + truth.heading * best).dot(truth.heading);
}

TEST(PeopleTest, SceneListsWalkingPeople) {
  auto scene = loadScene("hall-glass");
  ASSERT_TRUE(scene.ok());
  ASSERT_GE(scene->people.size(), 3u);
  ASSERT_LE(scene->people.size(), 6u);
  EXPECT_TRUE(scene->people[1].loop);
  EXPECT_FALSE(scene->people[0].loop);
  EXPECT_NEAR(scene->people[0].speed, 1.2, 1e-12);
  EXPECT_NEAR(scene->people[3].height, 1.68, 1e-12);
  const auto bad = parseScene(R"({"name": "x", "walls": [{"from": [0, 0], "to": [5, 0]}],
      "path": [[1, 1], [2, 1]], "people": [{"name": "p", "path": [[1, 1]]}]})", "x.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("people[0].path"), std::string::npos)
      << bad.error().message;
  const auto mode = parseScene(R"({"name": "x", "walls": [{"from": [0, 0], "to": [5, 0]}],
      "path": [[1, 1], [2, 1]], "people": [{"path": [[1, 1], [3, 1]], "mode": "run"}]})",
                               "x.json");
  ASSERT_FALSE(mode.ok());
  EXPECT_NE(mode.error().message.find("people[0].mode"), std::string::npos);
}

TEST(PeopleTest, WalkLoopsOrTurnsBackAtSpeed) {
  Person p;
  p.path = {{0, 0}, {4, 0}};
  p.speed = 2.0;
  EXPECT_NEAR(personPose(p, 1.0).position.x(), 2.0, 1e-12);
  EXPECT_NEAR(personPose(p, 3.0).position.x(), 2.0, 1e-12);  // on the way back
  EXPECT_NEAR(personPose(p, 3.0).heading.x(), -1.0, 1e-12);
  EXPECT_NEAR(personPose(p, 4.0).position.x(), 0.0, 1e-12);
  EXPECT_NEAR(personPeriodLength(p), 8.0, 1e-12);
  p.loop = true;
  p.path = {{0, 0}, {3, 0}, {3, 4}};  // closed by the 5 m way back to the start
  EXPECT_NEAR(personPeriodLength(p), 12.0, 1e-12);
  const auto pose = personPose(p, 4.5);  // 9 m: 2 m along the closing leg
  EXPECT_NEAR(pose.position.x(), 3.0 - 0.6 * 2, 1e-9);
  EXPECT_NEAR(pose.position.y(), 4.0 - 0.8 * 2, 1e-9);
  EXPECT_NEAR(personPose(p, 6.0 + 0.5).position.x(), 1.0, 1e-9);  // the next lap
}

TEST(PeopleTest, RaysMeetTheBodyOrPassAbove) {
  Crowd crowd;
  Person p;
  p.path = {{5, 0}, {5, 10}};  // walking +y: depth along y, width along x
  p.speed = 1.0;
  crowd.people = {p};
  crowd.timeOrigin = 100.0;
  const Eigen::Vector3f o(0, 2, 1.0f), x(1, 0, 0);
  const auto h = crowd.intersect(o, x, 0.1f, 50.0f, 102.0);  // person at (5, 2)
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.distance, 5.0 - 0.25, 1e-5);  // half the width
  EXPECT_NEAR(h.normal.x(), -1.0, 1e-5);
  EXPECT_FALSE(crowd.intersect(o, x, 0.1f, 50.0f, 105.0).hit());  // it has walked on
  EXPECT_FALSE(crowd.intersect(Eigen::Vector3f(0, 2, 1.9f), x, 0.1f, 50.0f, 102.0).hit());
  EXPECT_FALSE(crowd.intersect(o, x, 0.1f, 4.0f, 102.0).hit());  // beyond the range
  // From above, the head's top.
  const auto top = crowd.intersect(Eigen::Vector3f(5, 2, 3.0f), -Eigen::Vector3f::UnitZ(),
                                   0.1f, 50.0f, 102.0);
  ASSERT_TRUE(top.hit());
  EXPECT_NEAR(top.distance, 3.0 - 1.75, 1e-5);
  // Along y the body is its depth thick.
  const auto front = crowd.intersect(Eigen::Vector3f(5, -3, 1.0f), Eigen::Vector3f::UnitY(),
                                     0.1f, 50.0f, 102.0);
  ASSERT_TRUE(front.hit());
  EXPECT_NEAR(front.distance, 5.0 - 0.15, 1e-5);
}

TEST(PeopleTest, SweepSeesAPersonWhereItIsAtEachFiring) {
  const auto session = hallSession(true);
  const auto& crowd = session->caster().people();
  ASSERT_EQ(crowd.people.size(), 4u);
  const std::size_t k = sweepWithPersonAt(*session, 0, 2.0, 4.0);
  ASSERT_LT(k, session->sweepCount()) << "the walk never passes the crossing visitor";
  const auto sweep = session->sweep(k);
  ASSERT_EQ(sweep.surfaces.size(), sweep.cloud.size());
  std::size_t person = 0, onBody = 0, onBodyLater = 0, ghosts = 0;
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i) {
    if (sweep.surfaces[i] != SurfaceClass::Person) continue;
    const Eigen::Vector3d w = worldPoint(*session, sweep, i);
    if (!inHall(w)) {
      ++ghosts;
      continue;
    }
    ++person;
    const double t = sweep.startTime + sweep.cloud.time[i];
    // On the body's surface at its own firing time, within 4 sigma of the range noise.
    if (crowd.inside(w, t, 0.06) && !crowd.inside(w, t, -0.06)) ++onBody;
    if (crowd.inside(w, t + 0.5, 0.06)) ++onBodyLater;
  }
  EXPECT_GT(person, 100u);
  EXPECT_GE(onBody, person * 99 / 100) << onBody << " of " << person;
  EXPECT_LT(onBodyLater, person / 4) << "the points follow the body, not a still one";
  EXPECT_LT(ghosts, person);

  // The same sweep of the empty hall: nothing where the people were.
  const auto empty = hallSession(false);
  const auto bare = empty->sweep(k);
  std::size_t inBodies = 0, personReturns = 0;
  for (std::size_t i = 0; i < bare.cloud.size(); ++i) {
    personReturns += bare.surfaces[i] == SurfaceClass::Person ? 1 : 0;
    const Eigen::Vector3d w = worldPoint(*empty, bare, i);
    if (w.z() > crowd.floorZ + 0.1 && crowd.inside(w, bare.startTime + bare.cloud.time[i], 0.06)) ++inBodies;
  }
  EXPECT_EQ(personReturns, 0u);
  EXPECT_EQ(inBodies, 0u);
  EXPECT_GT(bare.cloud.size(), sweep.cloud.size() * 9 / 10);
}

TEST(PeopleTest, PeopleMoveBetweenSweepsBySpeedTimesDt) {
  const auto session = hallSession(true);
  const auto& crowd = session->caster().people();
  const std::size_t k = sweepWithPersonAt(*session, 0, 2.0, 4.0);
  ASSERT_LT(k, session->sweepCount());
  const std::size_t later = k + 5;  // 0.5 s on
  const auto a = session->sweep(k), b = session->sweep(later);
  const double ta = a.startTime, tb = b.startTime;
  const Person& person = crowd.people[0];
  // The person does not turn between the two sweeps.
  ASSERT_GT(personPose(person, ta - crowd.timeOrigin).heading.dot(
                personPose(person, tb - crowd.timeOrigin).heading),
            0.99);
  const double sa = fittedAlongPath(*session, a, 0, ta);
  const double sb = fittedAlongPath(*session, b, 0, tb);
  std::cout << "person moved " << sb - sa << " m, speed x dt " << person.speed * (tb - ta) << " m\n";
  EXPECT_NEAR(sb - sa, person.speed * (tb - ta), 0.02);
  const double trueA = personPose(person, ta - crowd.timeOrigin)
                           .position.dot(personPose(person, ta - crowd.timeOrigin).heading);
  EXPECT_NEAR(sa, trueA, 0.02);
}

}  // namespace
}  // namespace traverse::sim
