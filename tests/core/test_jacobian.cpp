// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "TestRobots.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"
#include "kinematics/Singularity.hpp"
#include "math/Rotation.hpp"

using namespace wb;

namespace {

Eigen::MatrixXd jacobianAt(const model::RobotModel& m, const Eigen::VectorXd& q, bool flange = false) {
  kinematics::KinematicsWorkspace ws(m);
  kinematics::forwardKinematics(m, q, ws);
  Eigen::MatrixXd J(6, m.dof());
  kinematics::geometricJacobian(m, ws, J, flange);
  return J;
}

}  // namespace

TEST(Jacobian, GeometricMatchesFiniteDifferencesOfFk) {
  std::mt19937 rng(2024);
  const double h = 1e-6;
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      const Eigen::MatrixXd J = jacobianAt(m, q);
      for (int i = 0; i < m.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const math::Transform Tp = kinematics::toolPose(m, qp), Tm = kinematics::toolPose(m, qm);
        const Eigen::Vector3d v = (Tp.p - Tm.p) / (2 * h);
        const Eigen::Vector3d w = math::rotationLog(Tp.R * Tm.R.transpose()) / (2 * h);
        EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-8) << name << " column " << i << " trial " << trial;
        EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-8) << name << " column " << i << " trial " << trial;
      }
    }
  }
}

TEST(Jacobian, AnalyticMatchesFiniteDifferencesOfRollPitchYaw) {
  std::mt19937 rng(99);
  const double h = 1e-6;
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    int checked = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      kinematics::KinematicsWorkspace ws(m);
      kinematics::forwardKinematics(m, q, ws);
      if (std::abs(std::cos(math::rotationToRpy(ws.tool.R).y())) < 0.05) continue;  // near the rpy singularity
      Eigen::MatrixXd Ja(6, m.dof());
      ASSERT_TRUE(kinematics::analyticJacobian(m, ws, Ja));
      for (int i = 0; i < m.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const math::Transform Tp = kinematics::toolPose(m, qp), Tm = kinematics::toolPose(m, qm);
        Eigen::Vector3d drpy = math::rotationToRpy(Tp.R) - math::rotationToRpy(Tm.R);
        for (int k = 0; k < 3; ++k) drpy[k] = math::wrapAngle(drpy[k]);
        EXPECT_LT((Ja.block<3, 1>(3, i) - drpy / (2 * h)).norm(), 1e-6) << name << " column " << i;
        EXPECT_LT((Ja.block<3, 1>(0, i) - (Tp.p - Tm.p) / (2 * h)).norm(), 1e-8);
      }
      ++checked;
    }
    EXPECT_GT(checked, 50) << name;
  }
}

TEST(Jacobian, FlangeReferencePointDiffersByTheToolLever) {
  const model::RobotModel m = model::loadRobot("rv2f");
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.1, 0.2, 1.0, 0.3, 0.4, 0.5).finished();
  const Eigen::MatrixXd Jt = jacobianAt(m, q), Jf = jacobianAt(m, q, true);
  const Eigen::Vector3d lever = kinematics::toolPose(m, q).p - kinematics::toolPose(m, q, true).p;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d w = Jf.block<3, 1>(3, i);
    EXPECT_LT((Jt.block<3, 1>(0, i) - (Jf.block<3, 1>(0, i) + w.cross(lever))).norm(), 1e-12);
  }
}

TEST(Jacobian, PseudoInverseEqualsTheClosedFormAwayFromSingularities) {
  std::mt19937 rng(5);
  const model::RobotModel m = model::loadRobot("puma560");
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd J = jacobianAt(m, test::randomConfiguration(m, rng));
    if (kinematics::analyseSingularity(m, J).sigmaMin < 0.05) continue;
    const Eigen::MatrixXd closed = J.transpose() * (J * J.transpose()).inverse();
    EXPECT_LT((kinematics::dampedPseudoInverse(J) - closed).cwiseAbs().maxCoeff(), 1e-9);
  }
  // At a singularity the damped inverse stays bounded.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  const Eigen::MatrixXd Js = jacobianAt(m, q);
  EXPECT_LT(kinematics::dampedPseudoInverse(Js).norm(), 1e4);
}

TEST(Jacobian, SingularPosesAreDetectedAndNamed) {
  const model::RobotModel rv = model::loadRobot("rv2f");
  Eigen::VectorXd q(6);
  q << 0.2, 0.3, 1.2, 0.4, 0.0, 0.1;  // J5 = 0: J4 and J6 aligned
  auto rep = kinematics::analyseSingularity(rv, jacobianAt(rv, q));
  EXPECT_TRUE(rep.singular);
  EXPECT_EQ(rep.rank, 5);
  ASSERT_EQ(rep.lostDirections.size(), 1u);
  EXPECT_EQ(rep.lostDirections[0], (std::vector<std::string>{"J4", "J6"}));
  EXPECT_LT(rep.manipulability, 1e-9);
  EXPECT_NE(rep.describe().find("J4+J6"), std::string::npos);

  q[4] = 0.7;
  rep = kinematics::analyseSingularity(rv, jacobianAt(rv, q));
  EXPECT_FALSE(rep.singular);
  EXPECT_GT(rep.sigmaMin, 1e-3);
  EXPECT_GT(rep.manipulability, 1e-6);

  // Planar two-link: stretched out (q2 = 0) loses the radial direction.
  const model::RobotModel tl = model::loadRobot("twolink");
  rep = kinematics::analyseSingularity(tl, jacobianAt(tl, Eigen::Vector2d(0.4, 0.0)));
  EXPECT_TRUE(rep.singular);
  EXPECT_EQ(rep.rank, 1);
  rep = kinematics::analyseSingularity(tl, jacobianAt(tl, Eigen::Vector2d(0.4, 1.0)));
  EXPECT_FALSE(rep.singular);
  EXPECT_NEAR(rep.manipulability, std::abs(std::sin(1.0)), 1e-9);  // |l1 l2 sin q2| for a planar 2R
}
