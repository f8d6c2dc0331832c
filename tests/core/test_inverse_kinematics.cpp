// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "TestRobots.hpp"
#include "kinematics/DlsIk.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/InverseKinematics.hpp"
#include "kinematics/SphericalWristIk.hpp"
#include "math/Rotation.hpp"

using namespace wb;

namespace {

void expectReproduces(const model::RobotModel& m, const kinematics::IkSolution& s, const math::Transform& target, double tol,
                      const std::string& what) {
  const math::Transform got = kinematics::toolPose(m, s.q);
  EXPECT_LT((got.p - target.p).norm(), tol) << what;
  EXPECT_LT(math::rotationLog(target.R * got.R.transpose()).norm(), tol) << what;
  EXPECT_EQ(m.firstJointOutsideLimits(s.q), -1) << what;
}

model::RobotModel withoutLimits(model::RobotModel m) {
  for (auto& j : m.joints) j.limits.min = -2 * M_PI, j.limits.max = 2 * M_PI;
  return m;
}

}  // namespace

TEST(InverseKinematics, ClosedFormAppliesToSphericalWristArmsOnly) {
  for (const char* name : {"rv2f", "puma560", "irp6"}) {
    std::string why;
    EXPECT_TRUE(kinematics::SphericalWristIk::create(model::loadRobot(name), &why).has_value()) << name << ": " << why;
  }
  std::string why;
  EXPECT_FALSE(kinematics::SphericalWristIk::create(model::loadRobot("stanford"), &why));
  EXPECT_NE(why.find("prismatic"), std::string::npos);
  EXPECT_FALSE(kinematics::SphericalWristIk::create(model::loadRobot("twolink"), &why));
}

TEST(InverseKinematics, EveryClosedFormSolutionReproducesThePose) {
  std::mt19937 rng(31);
  for (const char* name : {"rv2f", "puma560", "irp6"}) {
    const model::RobotModel m = model::loadRobot(name);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      const math::Transform target = kinematics::toolPose(m, q);
      const kinematics::IkResult r = kinematics::solveIk(m, target, q);
      ASSERT_TRUE(r.reachable) << name << " trial " << trial << ": " << r.message;
      EXPECT_EQ(r.method, "analytic");
      for (const auto& s : r.solutions) expectReproduces(m, s, target, 1e-9, std::string(name));
      // The configuration we started from is among the solutions, and first (nearest the seed).
      EXPECT_LT((r.solutions.front().q - q).cwiseAbs().maxCoeff(), 1e-7) << name << " trial " << trial;
      for (const auto& s : r.solutions) {
        EXPECT_TRUE(s.shoulder == "front" || s.shoulder == "back");
        EXPECT_TRUE(s.elbow == "up" || s.elbow == "down");
        EXPECT_EQ(s.wrist, std::sin(s.q[4]) >= 0 ? "noflip" : "flip");
      }
    }
  }
}

TEST(InverseKinematics, WithoutLimitsAGenericPoseHasEightDistinctSolutions) {
  std::mt19937 rng(8);
  for (const char* name : {"puma560", "rv2f"}) {
    const model::RobotModel m = withoutLimits(model::loadRobot(name));
    const auto ik = kinematics::SphericalWristIk::create(m);
    ASSERT_TRUE(ik);
    int eight = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng, 0.3);
      const math::Transform target = kinematics::toolPose(m, q);
      const kinematics::IkResult r = ik->solve(target, q);
      for (const auto& s : r.solutions) expectReproduces(m, s, target, 1e-9, name);
      std::set<std::string> labels;
      for (const auto& s : r.solutions) labels.insert(s.shoulder + s.elbow + s.wrist);
      EXPECT_EQ(labels.size(), r.solutions.size()) << "each solution has its own configuration label";
      if (r.solutions.size() == 8) ++eight;
    }
    EXPECT_GE(eight, 15) << name << ": most generic poses inside the workspace have 8 solutions";
  }
}

TEST(InverseKinematics, JointLimitsExcludeSolutionsAndTheyAreReported) {
  const model::RobotModel m = model::loadRobot("rv2f");
  Eigen::VectorXd q(6);
  q << 0.3, 0.2, 1.4, 0.4, 0.6, 0.2;
  const math::Transform target = kinematics::toolPose(m, q);
  const kinematics::IkResult limited = kinematics::solveIk(m, target, q);
  const kinematics::IkResult free = kinematics::SphericalWristIk::create(withoutLimits(m))->solve(target, q);
  EXPECT_LT(limited.solutions.size(), free.solutions.size());
  EXPECT_EQ(limited.solutions.size() + limited.outsideLimits.size(), free.solutions.size());
  for (const auto& s : limited.outsideLimits) EXPECT_NE(m.firstJointOutsideLimits(s.q), -1);
}

TEST(InverseKinematics, UnreachablePosesSaySoWithTheBestResidual) {
  for (const char* name : {"rv2f", "stanford"}) {
    const model::RobotModel m = model::loadRobot(name);
    math::Transform far;
    far.p = {3.0, 0.0, 0.5};
    const kinematics::IkResult r = kinematics::solveIk(m, far, m.homeConfiguration());
    EXPECT_FALSE(r.reachable) << name;
    EXPECT_GT(r.residual, 0.5) << name;
    EXPECT_FALSE(r.message.empty());
    ASSERT_FALSE(r.solutions.empty()) << "the closest configuration is returned";
    EXPECT_EQ(m.firstJointOutsideLimits(r.solutions.front().q), -1);
  }
}

TEST(InverseKinematics, DampedLeastSquaresRoundTripsAnyChain) {
  std::mt19937 rng(77);
  for (const char* name : {"stanford", "rv2f", "irp6"}) {
    const model::RobotModel m = model::loadRobot(name);
    int ok = 0;
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng, 0.05);
      const math::Transform target = kinematics::toolPose(m, q);
      // Seed near the answer, as trajectories do from knot to knot.
      Eigen::VectorXd seed = q;
      for (int i = 0; i < m.dof(); ++i) seed[i] += 0.1 * std::sin(3.0 * i + trial);
      const kinematics::IkResult r = kinematics::solveDls(m, target, m.clampToLimits(seed));
      if (r.reachable) {
        ++ok;
        expectReproduces(m, r.solutions.front(), target, 1e-9, name);
      }
    }
    EXPECT_GE(ok, 28) << name;
  }
  // Two-link: a reachable point with the planar orientation it implies.
  const model::RobotModel tl = model::loadRobot("twolink");
  const math::Transform target = kinematics::toolPose(tl, Eigen::Vector2d(0.7, -1.1));
  const kinematics::IkResult r = kinematics::solveDls(tl, target, Eigen::Vector2d(0.5, -0.5));
  ASSERT_TRUE(r.reachable);
  expectReproduces(tl, r.solutions.front(), target, 1e-9, "twolink");
}
