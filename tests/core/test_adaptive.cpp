// SPDX-License-Identifier: Apache-2.0
// The regressor against the independent Euler-Lagrange dynamics, and the filtered-error
// adaptive controller learning an arm it starts knowing nothing about.
#include <gtest/gtest.h>

#include <random>

#include "TestRobots.hpp"
#include "control/Gains.hpp"
#include "control/IndependentJointPid.hpp"
#include "control/PdNeural.hpp"
#include "control/Regressor.hpp"
#include "control/SlotineLi.hpp"
#include "control/TrackingSimulation.hpp"
#include "dynamics/Actuation.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/EulerLagrange.hpp"
#include "model/RobotLoader.hpp"
#include "trajectory/JointMove.hpp"

using namespace wb;

namespace {
/// Out and back between two poses of the two-link arm, one second per leg: learning shows as
/// a smaller error on the later passes.
std::unique_ptr<trajectory::JointTrajectory> outAndBack(int legs) {
  Eigen::VectorXd a(2), b(2);
  a << 0.2, 0.3;
  b << 1.2, -0.6;
  trajectory::Knots k;
  for (int i = 0; i <= legs; ++i) {
    k.t.push_back(i);
    k.q.push_back(i % 2 ? b : a);
  }
  k.qd = k.qdd = std::vector<Eigen::VectorXd>(k.t.size(), Eigen::VectorXd::Zero(2));
  return trajectory::approximate(trajectory::Method::Spline3, k);
}

double maxErrorBetween(const control::TrackingResult& r, double t0, double t1) {
  double e = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= t0 && r.t[i] < t1) e = std::max(e, (r.qRef[i] - r.q[i]).cwiseAbs().maxCoeff());
  return e;
}
}  // namespace

TEST(Regressor, TimesTheModelsParametersIsTheEulerLagrangeDynamics) {
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0, 1);
  for (const auto& name : test::shippedRobots()) {
    const auto m = model::loadRobot(name);
    const int n = m.dof();
    dynamics::DynamicsOptions opt;  // rigid bodies
    control::Regressor reg(m);
    const Eigen::VectorXd phi = reg.parametersOf(m, opt);
    ASSERT_EQ(phi.size(), 10 * n);
    dynamics::DynamicsWorkspace ws(m);
    Eigen::MatrixXd Y(n, reg.parameters()), M(n, n), C(n, n);
    Eigen::VectorXd gr(n);
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      Eigen::VectorXd qd(n), v(n), a(n);
      for (int i = 0; i < n; ++i) qd[i] = g(rng), v[i] = g(rng), a[i] = g(rng);
      reg.compute(q, qd, v, a, Y);
      dynamics::massMatrixLagrange(m, q, ws, M);
      dynamics::coriolisMatrix(m, q, qd, ws, C);
      dynamics::gravityLagrange(m, q, ws, gr);
      const Eigen::VectorXd expected = M * a + C * v + gr;
      EXPECT_LT((Y * phi - expected).cwiseAbs().maxCoeff(), 1e-9 * (1 + expected.cwiseAbs().maxCoeff())) << name;
    }
  }
}

TEST(Regressor, ActuationColumnsMatchMotorsAndFriction) {
  const auto m = model::loadRobot("puma560");
  dynamics::DynamicsOptions opt;
  opt.motors = opt.friction = true;
  opt.smoothVelocity = 1e-3;
  control::Regressor reg(m, true, opt.smoothVelocity);
  const Eigen::VectorXd phi = reg.parametersOf(m, opt);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  dynamics::DynamicsWorkspace ws(m);
  Eigen::MatrixXd Y(6, reg.parameters());
  Eigen::VectorXd tau(6);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    Eigen::VectorXd qd(6), a(6);
    for (int i = 0; i < 6; ++i) qd[i] = g(rng), a[i] = g(rng);
    reg.compute(q, qd, qd, a, Y);  // v = qd: plain inverse dynamics
    dynamics::inverseDynamicsFull(m, q, qd, a, opt, ws, tau);
    EXPECT_LT((Y * phi - tau).cwiseAbs().maxCoeff(), 1e-9 * (1 + tau.cwiseAbs().maxCoeff()));
  }
}

TEST(SlotineLi, LearnsAnArmItStartsKnowingNothingAbout) {
  const auto m = model::loadRobot("twolink");
  const auto ref = outAndBack(4);
  control::Regressor probe(m);
  control::SlotineLiGains g{Eigen::VectorXd::Constant(2, 10), Eigen::VectorXd::Constant(2, 20),
                            Eigen::VectorXd::Constant(probe.parameters(), 5)};
  control::SlotineLi ad(m, g, Eigen::VectorXd::Zero(probe.parameters()));
  control::TrackingOptions o;
  o.dt = 1e-3;
  const auto r = control::simulateTracking(m, ad, *ref, 4.0, o);
  ASSERT_TRUE(r.healthy);
  const double first = maxErrorBetween(r, 0, 2), second = maxErrorBetween(r, 2, 4);
  EXPECT_LT(second, 0.5 * first) << "first pass " << first << ", second " << second;
  EXPECT_LT(second, 0.05);
  // The estimate moved towards the arm: the predicted torque on the reference is close now.
  const Eigen::VectorXd phiTrue = probe.parametersOf(m);
  Eigen::MatrixXd Y(2, probe.parameters());
  Eigen::VectorXd q(2), qd(2), qdd(2);
  ref->evaluate(3.5, q, qd, qdd);
  probe.compute(q, qd, qd, qdd, Y);
  const Eigen::VectorXd tauTrue = Y * phiTrue, tauEst = Y * ad.estimate();
  EXPECT_LT((tauEst - tauTrue).norm(), 0.3 * tauTrue.norm());
  EXPECT_THROW(control::SlotineLi(m, {Eigen::VectorXd::Constant(2, -1), g.kd, g.gamma}, ad.estimate()), control::GainError);
}

TEST(PdNeural, LearnsWhatThePdAloneLeaves) {
  const auto m = model::loadRobot("twolink");
  const auto ref = outAndBack(6);
  control::PdNeuralGains g;
  g.lambda = Eigen::VectorXd::Constant(2, 5);
  g.kv = Eigen::VectorXd::Constant(2, 10);
  g.hidden = 30;
  g.learningRate = Eigen::VectorXd::Constant(2, 20);
  control::PdNeural nn(2, g);
  // The same PD without the network: tau = kv (e' + lambda e).
  control::JointGains pdGains;
  pdGains.kp = g.kv.cwiseProduct(g.lambda);
  pdGains.kd = g.kv;
  control::IndependentJointPid pd(pdGains, Eigen::VectorXd::Ones(2));
  control::TrackingOptions o;
  o.dt = 1e-3;
  const auto withNet = control::simulateTracking(m, nn, *ref, 6.0, o);
  const auto plain = control::simulateTracking(m, pd, *ref, 6.0, o);
  ASSERT_TRUE(withNet.healthy && plain.healthy);
  const double lastNet = maxErrorBetween(withNet, 4, 6), lastPd = maxErrorBetween(plain, 4, 6);
  EXPECT_LT(lastNet, 0.5 * lastPd) << "network " << lastNet << ", PD alone " << lastPd;
  EXPECT_LT(lastNet, maxErrorBetween(withNet, 0, 2)) << "it improves with time";
  EXPECT_TRUE(nn.outputWeights().allFinite());
  g.kv[1] = 0;
  EXPECT_THROW(control::PdNeural(2, g), control::GainError);
}
