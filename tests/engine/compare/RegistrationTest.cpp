// Registration on the lab-13m scene's reference cloud: B is other samples of the building,
// with 3 mm of noise, moved by a known transform; ICP (from the identity, and from the
// coarse plane-based alignment with no guess) must recover it within the 1 mm and
// 0.05 degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "SceneReference.hpp"
#include "compare/CoarseAlignment.hpp"
#include "compare/Registration.hpp"

namespace traverse {
namespace {

constexpr double kDeg = M_PI / 180.0;

const PointCloud& lab() {
  static const PointCloud ref = test::sceneReference("lab-13m").cloud;
  return ref;
}

PointCloud every(std::size_t first, std::size_t step) {
  PointCloud c;
  c.origin = lab().origin;
  for (std::size_t i = first; i < lab().size(); i += step) c.positions.push_back(lab().positions[i]);
  return c;
}

// B's world points are T_a_b^-1 applied to the building's, plus noise; B keeps its own
// origin (its first point) so the two clouds' frames differ.
PointCloud movedCopy(const Eigen::Isometry3d& T_a_b, float sigma) {
  const PointCloud src = every(1, 4);
  PointCloud b;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, sigma);
  const Eigen::Isometry3d T_b_a = T_a_b.inverse();
  b.origin = T_b_a * src.world(0);
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Eigen::Vector3d p = T_b_a * src.world(i) - b.origin;
    b.positions.push_back(p.cast<float>() + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
  }
  return b;
}

Eigen::Isometry3d transform(double yawDeg, double pitchDeg, double rollDeg,
                            const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yawDeg * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitchDeg * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rollDeg * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

// Rotation error [deg] and translation error [m] of `got` against `truth`, as the motion
// of the cloud's centre (a rotation about a far origin would read as a translation).
std::pair<double, double> errors(const Eigen::Isometry3d& got, const Eigen::Isometry3d& truth,
                                 const Eigen::Vector3d& centre) {
  const Eigen::Isometry3d e = truth.inverse() * got;
  const double angle = Eigen::AngleAxisd(e.linear()).angle() / kDeg;
  return {angle, (got * centre - truth * centre).norm()};
}

TEST(Registration, KnownTransformRecoveredByIcpWithinAMillimetre) {
  const PointCloud a = every(0, 4);
  const Eigen::Isometry3d truth = transform(3.0, 1.5, -2.0, {0.25, -0.18, 0.12});
  const PointCloud b = movedCopy(truth, 0.003f);
  compare::RegistrationSettings s;
  auto r = compare::registerClouds(a, b, Eigen::Isometry3d::Identity(), s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Eigen::Vector3d centre = a.world(a.size() / 2);
  const auto [angle, shift] = errors(r->T_a_b, truth, centre);
  std::cout << "ICP: " << r->iterations << " iterations, converged " << r->converged << ", rmse "
            << r->rmse << " m, overlap " << r->overlap << ", samples " << r->samples
            << "; error " << angle << " deg, " << shift * 1000 << " mm\n";
  EXPECT_TRUE(r->converged);
  EXPECT_LT(angle, 0.05);
  EXPECT_LT(shift, 0.001);
  EXPECT_GT(r->overlap, 0.95);
  EXPECT_LT(r->rmse, 0.02);
}

TEST(Registration, NoGuessCoarsePlanesThenIcp) {
  const PointCloud a = every(0, 4);
  const Eigen::Isometry3d truth = transform(35.0, 2.0, -1.0, {1.5, -0.8, 0.3});
  const PointCloud b = movedCopy(truth, 0.003f);
  auto coarse = compare::coarseAlignment(a, b);
  ASSERT_TRUE(coarse.ok()) << coarse.error().message;
  const Eigen::Vector3d centre = a.world(a.size() / 2);
  const auto [ca, cs] = errors(coarse->T_a_b, truth, centre);
  std::cout << "coarse: " << coarse->planesA << "/" << coarse->planesB << " planes, "
            << coarse->hypotheses << " hypotheses, inliers " << coarse->inlierShare << "; error "
            << ca << " deg, " << cs * 1000 << " mm\n";
  EXPECT_LT(ca, 2.0);
  EXPECT_LT(cs, 0.15);
  auto r = compare::registerClouds(a, b, compare::RegistrationSettings{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto [angle, shift] = errors(r->T_a_b, truth, centre);
  std::cout << "coarse + ICP: " << r->iterations << " iterations, rmse " << r->rmse
            << " m; error " << angle << " deg, " << shift * 1000 << " mm\n";
  EXPECT_TRUE(r->coarse);
  EXPECT_LT(angle, 0.05);
  EXPECT_LT(shift, 0.001);
}

TEST(Registration, SameOnOneAndTwoThreads) {
  const PointCloud a = every(0, 8);
  const PointCloud b = movedCopy(transform(1.0, 0, 0, {0.05, 0, 0}), 0.003f);
  compare::RegistrationSettings s;
  s.maxSamples = 20000;
  auto two = compare::registerClouds(a, b, Eigen::Isometry3d::Identity(), s);
  s.threads = 1;
  auto one = compare::registerClouds(a, b, Eigen::Isometry3d::Identity(), s);
  ASSERT_TRUE(one.ok() && two.ok());
  EXPECT_EQ(one->T_a_b.matrix(), two->T_a_b.matrix());
  EXPECT_EQ(one->rmse, two->rmse);
}

TEST(Registration, BadInputIsAClearError) {
  const PointCloud a = every(0, 64);
  PointCloud far = a;
  far.origin += Eigen::Vector3d(100, 0, 0);
  auto r = compare::registerClouds(a, far, Eigen::Isometry3d::Identity(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("do not overlap"), std::string::npos) << r.error().message;
  PointCloud one;
  one.positions.push_back(Eigen::Vector3f::Zero());
  EXPECT_FALSE(compare::registerClouds(a, one, Eigen::Isometry3d::Identity(), {}).ok());
  EXPECT_FALSE(compare::registerClouds(a, PointCloud{}, Eigen::Isometry3d::Identity(), {}).ok());
  compare::RegistrationSettings s;
  s.trim = 0;
  EXPECT_FALSE(s.validate().ok());
  s = {};
  s.maxCorrespondence = -1;
  EXPECT_FALSE(compare::registerClouds(a, a, Eigen::Isometry3d::Identity(), s).ok());
  // A single flat floor has no three independent plane directions.
  PointCloud floor;
  for (int x = 0; x < 200; ++x)
    for (int y = 0; y < 200; ++y) floor.positions.emplace_back(x * 0.02f, y * 0.02f, 0.0f);
  auto c = compare::coarseAlignment(floor, floor);
  ASSERT_FALSE(c.ok());
  std::cout << c.error().message << "\n";
}

}  // namespace
}  // namespace traverse
