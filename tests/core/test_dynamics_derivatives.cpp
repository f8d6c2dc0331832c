// SPDX-License-Identifier: Apache-2.0
// The analytic derivatives of inverse and forward dynamics against central differences of
// the functions they differentiate (Newton-Euler, and forward dynamics by composite bodies),
// on every shipped robot at seeded random states: 1e-6 relative to the largest entry. The
// forward-dynamics case also runs with motors and smooth friction. A second truth for
// d tau / d qdd-free terms: d tau / d qd at qd = 0 vanishes (Coriolis is quadratic in qd), and
// d g / d q is the derivative of the gravity torque alone. No allocation.
#include <gtest/gtest.h>

#include <random>

#include "CountingAllocator.hpp"
#include "TestRobots.hpp"
#include "dynamics/DynamicsDerivatives.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/NewtonEuler.hpp"

using namespace wb;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

double relativeError(const MatrixXd& a, const MatrixXd& b) {
  const double scale = std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()});
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

struct Fd {
  MatrixXd dq, dqd, dtau;
};

/// Central differences of tau = ID(q, qd, qdd), step h.
Fd inverseByDifferences(const model::RobotModel& m, const test::State& s, dynamics::DynamicsWorkspace& ws, double h = 1e-6) {
  const int n = m.dof();
  Fd r{MatrixXd(n, n), MatrixXd(n, n), {}};
  VectorXd tp(n), tm(n);
  for (int j = 0; j < n; ++j) {
    VectorXd qp = s.q, qm = s.q;
    qp[j] += h, qm[j] -= h;
    dynamics::inverseDynamics(m, qp, s.qd, s.qdd, ws, tp);
    dynamics::inverseDynamics(m, qm, s.qd, s.qdd, ws, tm);
    r.dq.col(j) = (tp - tm) / (2 * h);
    VectorXd vp = s.qd, vm = s.qd;
    vp[j] += h, vm[j] -= h;
    dynamics::inverseDynamics(m, s.q, vp, s.qdd, ws, tp);
    dynamics::inverseDynamics(m, s.q, vm, s.qdd, ws, tm);
    r.dqd.col(j) = (tp - tm) / (2 * h);
  }
  return r;
}

Fd forwardByDifferences(const model::RobotModel& m, const VectorXd& q, const VectorXd& qd, const VectorXd& tau,
                        const dynamics::DynamicsOptions& opt, dynamics::DynamicsWorkspace& ws, double h = 1e-6) {
  const int n = m.dof();
  Fd r{MatrixXd(n, n), MatrixXd(n, n), MatrixXd(n, n)};
  VectorXd ap(n), am(n);
  for (int j = 0; j < n; ++j) {
    VectorXd p = q, mm = q;
    p[j] += h, mm[j] -= h;
    EXPECT_TRUE(dynamics::forwardDynamics(m, p, qd, tau, opt, ws, ap));
    EXPECT_TRUE(dynamics::forwardDynamics(m, mm, qd, tau, opt, ws, am));
    r.dq.col(j) = (ap - am) / (2 * h);
    p = qd, mm = qd;
    p[j] += h, mm[j] -= h;
    EXPECT_TRUE(dynamics::forwardDynamics(m, q, p, tau, opt, ws, ap));
    EXPECT_TRUE(dynamics::forwardDynamics(m, q, mm, tau, opt, ws, am));
    r.dqd.col(j) = (ap - am) / (2 * h);
    p = tau, mm = tau;
    p[j] += h, mm[j] -= h;
    EXPECT_TRUE(dynamics::forwardDynamics(m, q, qd, p, opt, ws, ap));
    EXPECT_TRUE(dynamics::forwardDynamics(m, q, qd, mm, opt, ws, am));
    r.dtau.col(j) = (ap - am) / (2 * h);
  }
  return r;
}

}  // namespace

TEST(DynamicsDerivatives, InverseDynamicsMatchesDifferencesOnEveryRobot) {
  std::mt19937 rng(24);
  for (const auto& name : test::shippedRobots()) {
    const auto m = std::make_shared<const model::RobotModel>(model::loadRobot(name));
    const int n = m->dof();
    dynamics::DynamicsWorkspace ws(*m);
    dynamics::DerivativesWorkspace dws(*m);
    MatrixXd dq(n, n), dqd(n, n);
    VectorXd tau(n), tauRef(n);
    double worst = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const test::State s = test::randomState(*m, rng);
      dynamics::inverseDynamicsDerivatives(*m, s.q, s.qd, s.qdd, m->gravity, dws, dq, dqd, &tau);
      dynamics::inverseDynamics(*m, s.q, s.qd, s.qdd, ws, tauRef);
      ASSERT_LT((tau - tauRef).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, tauRef.cwiseAbs().maxCoeff())) << name;
      const Fd fd = inverseByDifferences(*m, s, ws);
      worst = std::max({worst, relativeError(dq, fd.dq), relativeError(dqd, fd.dqd)});
      EXPECT_LT(relativeError(dq, fd.dq), 1e-6) << name << " trial " << trial << "\n" << dq << "\n\n" << fd.dq;
      EXPECT_LT(relativeError(dqd, fd.dqd), 1e-6) << name << " trial " << trial << "\n" << dqd << "\n\n" << fd.dqd;
    }
    RecordProperty(name + "_worst", std::to_string(worst));
  }
}

TEST(DynamicsDerivatives, VelocityDerivativeVanishesAtRestAndGravityAloneMatches) {
  std::mt19937 rng(5);
  for (const auto& name : test::shippedRobots()) {
    const auto m = std::make_shared<const model::RobotModel>(model::loadRobot(name));
    const int n = m->dof();
    dynamics::DynamicsWorkspace ws(*m);
    dynamics::DerivativesWorkspace dws(*m);
    MatrixXd dq(n, n), dqd(n, n), dg(n, n);
    const VectorXd q = test::randomConfiguration(*m, rng), zero = VectorXd::Zero(n);
    dynamics::inverseDynamicsDerivatives(*m, q, zero, zero, m->gravity, dws, dq, dqd);
    EXPECT_LT(dqd.cwiseAbs().maxCoeff(), 1e-12) << name;  // quadratic in qd
    // Gravity torque by its own function, differenced.
    VectorXd gp(n), gm(n);
    for (int j = 0; j < n; ++j) {
      VectorXd p = q, mm = q;
      p[j] += 1e-6, mm[j] -= 1e-6;
      dynamics::gravityTorque(*m, p, ws, gp);
      dynamics::gravityTorque(*m, mm, ws, gm);
      dg.col(j) = (gp - gm) / 2e-6;
    }
    EXPECT_LT(relativeError(dq, dg), 1e-6) << name;
  }
}

TEST(DynamicsDerivatives, ForwardDynamicsMatchesDifferencesOnEveryRobot) {
  std::mt19937 rng(2018);
  for (const auto& name : test::shippedRobots()) {
    const auto m = std::make_shared<const model::RobotModel>(model::loadRobot(name));
    const int n = m->dof();
    dynamics::DynamicsWorkspace ws(*m);
    dynamics::DerivativesWorkspace dws(*m);
    MatrixXd aq(n, n), aqd(n, n), atau(n, n);
    VectorXd qdd(n), qddRef(n), tau(n);
    std::vector<dynamics::DynamicsOptions> options(1);
    options.push_back({true, true, 0.05});  // motors and smooth friction (where the file has motors)
    for (const auto& opt : options)
      for (int trial = 0; trial < 10; ++trial) {
        const test::State s = test::randomState(*m, rng);
        dynamics::inverseDynamicsFull(*m, s.q, s.qd, s.qdd, opt, ws, tau);  // a torque that makes qdd = s.qdd
        ASSERT_TRUE(dynamics::forwardDynamicsDerivatives(*m, s.q, s.qd, tau, opt, dws, qdd, aq, aqd, atau)) << name;
        ASSERT_TRUE(dynamics::forwardDynamics(*m, s.q, s.qd, tau, opt, ws, qddRef));
        EXPECT_LT((qdd - qddRef).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, qddRef.cwiseAbs().maxCoeff())) << name;
        const Fd fd = forwardByDifferences(*m, s.q, s.qd, tau, opt, ws);
        EXPECT_LT(relativeError(aq, fd.dq), 1e-6) << name << (opt.motors ? " motors" : "") << " trial " << trial;
        EXPECT_LT(relativeError(aqd, fd.dqd), 1e-6) << name << (opt.motors ? " motors" : "") << " trial " << trial;
        EXPECT_LT(relativeError(atau, fd.dtau), 1e-6) << name << (opt.motors ? " motors" : "") << " trial " << trial;
      }
  }
}

TEST(DynamicsDerivatives, CatchesAWrongTerm) {
  // The comparison can fail: drop the Coriolis part (differentiate at qd = 0 instead) and the
  // velocity derivative no longer matches.
  const auto m = std::make_shared<const model::RobotModel>(model::loadRobot("puma560"));
  std::mt19937 rng(1);
  const test::State s = test::randomState(*m, rng);
  const int n = m->dof();
  dynamics::DynamicsWorkspace ws(*m);
  dynamics::DerivativesWorkspace dws(*m);
  MatrixXd dq(n, n), dqd(n, n);
  dynamics::inverseDynamicsDerivatives(*m, s.q, VectorXd::Zero(n), s.qdd, m->gravity, dws, dq, dqd);
  const Fd fd = inverseByDifferences(*m, s, ws);
  EXPECT_GT(relativeError(dqd, fd.dqd), 1e-3);
  EXPECT_GT(relativeError(dq, fd.dq), 1e-6);
}

TEST(DynamicsDerivatives, AllocateNothing) {
  ASSERT_TRUE(test::counterCounts());
  const auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const int n = m->dof();
  dynamics::DerivativesWorkspace dws(*m);
  MatrixXd aq(n, n), aqd(n, n), atau(n, n);
  VectorXd qdd(n), tau = VectorXd::Constant(n, 0.3), q = VectorXd::Constant(n, 0.2), qd = VectorXd::Constant(n, 0.4);
  dynamics::DynamicsOptions opt{true, true, 0.05};
  ASSERT_TRUE(dynamics::forwardDynamicsDerivatives(*m, q, qd, tau, opt, dws, qdd, aq, aqd, atau));
  {
    test::AllocationCheck check;
    for (int i = 0; i < 10; ++i) (void)dynamics::forwardDynamicsDerivatives(*m, q, qd, tau, opt, dws, qdd, aq, aqd, atau);
    EXPECT_EQ(check.count(), 0);
  }
}
