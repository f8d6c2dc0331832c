// SPDX-License-Identifier: Apache-2.0
// Tracking controllers: Riccati solutions against a known closed form and their residuals,
// gain checks, and each controller on the simulated RV-2F (rigid bodies, gravity) tracking a
// joint move in virtual time, asserting the physical claims (not exact numbers).
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>
#include <random>

#include "control/IndependentJointPid.hpp"
#include "control/Lqr.hpp"
#include "control/ModelBasedControllers.hpp"
#include "control/Riccati.hpp"
#include "control/TrackingSimulation.hpp"
#include "dynamics/MassMatrix.hpp"
#include "model/RobotLoader.hpp"
#include "study/ControllerRun.hpp"
#include "trajectory/JointMove.hpp"

using namespace wb;

TEST(Riccati, DoubleIntegratorMatchesTheClosedForm) {
  Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Identity(1, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const auto r = control::solveCare(A, B, Q, R);
  ASSERT_TRUE(r.converged);
  Eigen::MatrixXd P(2, 2);
  P << std::sqrt(3.0), 1, 1, std::sqrt(3.0);  // K = [1, sqrt(3)]
  EXPECT_LT((r.P - P).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(r.residual, 1e-10);
}

TEST(Riccati, RandomSystemsHaveSmallResidualsAndStabilise) {
  std::mt19937 rng(42);
  std::normal_distribution<double> g(0, 1);
  for (int k = 0; k < 50; ++k) {
    const int n = 2 + k % 6, m = 1 + k % 3;
    Eigen::MatrixXd A(n, n), B(n, m), C(n, n), D(m, m);
    for (int i = 0; i < n * n; ++i) A.data()[i] = g(rng), C.data()[i] = g(rng);
    for (int i = 0; i < n * m; ++i) B.data()[i] = g(rng);
    for (int i = 0; i < m * m; ++i) D.data()[i] = g(rng);
    const Eigen::MatrixXd Q = C * C.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd R = D * D.transpose() + 0.5 * Eigen::MatrixXd::Identity(m, m);
    const auto r = control::solveCare(A, B, Q, R);
    ASSERT_TRUE(r.converged) << k;
    const double scale = 1 + r.P.cwiseAbs().maxCoeff() * (1 + A.cwiseAbs().maxCoeff());
    EXPECT_LT(r.residual / scale, 1e-9) << k;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.P).eigenvalues().minCoeff(), 0) << k;
    const Eigen::MatrixXd K = R.llt().solve(B.transpose() * r.P);
    EXPECT_LT((A - B * K).eigenvalues().real().maxCoeff(), 0) << k;
  }
  EXPECT_THROW(control::solveCare(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Identity(2, 2),
                                  -Eigen::MatrixXd::Identity(1, 1)),
               std::invalid_argument);
}

TEST(Gains, BadGainsNameTheJointAndTheCondition) {
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(3);
  auto message = [&](const control::JointGains& g) {
    try {
      control::checkGains(g, 3, ones, "PID");
    } catch (const control::GainError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto g = control::JointGains::uniform(3, 100, 20, 10);
  EXPECT_EQ(message(g), "");
  g.kp[1] = -1;
  EXPECT_NE(message(g).find("joint 2: kp must be > 0"), std::string::npos) << message(g);
  g = control::JointGains::uniform(3, 100, 20, 10);
  g.ki[2] = 5000;  // kd kp = 2000 < 5000
  EXPECT_NE(message(g).find("joint 3: unstable PID: Routh-Hurwitz"), std::string::npos) << message(g);
  g = control::JointGains::uniform(3, 100, std::nan(""), 0);
  EXPECT_NE(message(g).find("not a finite number"), std::string::npos);
  g = control::JointGains::uniform(2, 100, 20, 0);
  EXPECT_NE(message(g).find("expected 3 gains"), std::string::npos);
}

namespace {
struct Rig {
  model::RobotModel m = model::loadRobot("rv2f");
  Eigen::VectorXd q0, q1, inertia;
  std::unique_ptr<trajectory::JointTrajectory> move;
  Rig() {
    q0 = m.readyPose();
    q1 = q0;
    q1 << 0.8, -0.4, 1.2, 0.5, 1.2, -0.6;
    move = trajectory::jointMove(m, q0, q1, 0.5);
    dynamics::DynamicsWorkspace ws(m);
    Eigen::MatrixXd M(6, 6);
    dynamics::massMatrix(m, q0, ws, M);
    inertia = M.diagonal();
  }
  control::TrackingResult run(control::TorqueController& c, double extra = 1.0) {
    control::TrackingOptions o;
    o.dt = 1e-3;
    return control::simulateTracking(m, c, *move, move->endTime() + extra, o);
  }
};
}  // namespace

TEST(Controllers, ComputedTorqueTracksAnExactModelClosely) {
  Rig r;
  control::ComputedTorque ct(r.m, control::JointGains::uniform(6, 400, 40));
  const auto res = r.run(ct);
  ASSERT_TRUE(res.healthy);
  EXPECT_LT(res.maxError, 2e-3);
  EXPECT_LT(res.finalError, 1e-4);
  auto pid = control::JointGains::uniform(6, 400, 40, 1000);
  control::ComputedTorque ctPid(r.m, pid);
  const auto resPid = r.run(ctPid);
  EXPECT_LT(resPid.maxError, 2e-3);
  EXPECT_LT(resPid.finalError, 1e-4);
}

TEST(Controllers, PdLeavesAGravityOffsetThatPidAndPdPlusRemove) {
  Rig r;
  const auto g = control::JointGains::fromBandwidth(r.inertia, 25, 1.0);
  control::IndependentJointPid pd(g, r.inertia);
  auto gi = g;
  gi.ki = g.kp * 4.0;  // kd kp = 50 wn^3 m^2 > m ki = 4 wn^2 m^2: Hurwitz holds
  control::IndependentJointPid pid(gi, r.inertia);
  control::PdGravity pdPlus(r.m, g);
  const auto a = r.run(pd, 3.0), b = r.run(pid, 3.0), c = r.run(pdPlus, 3.0);
  ASSERT_TRUE(a.healthy && b.healthy && c.healthy);
  EXPECT_GT(a.finalError, 1e-2) << "plain PD sags under gravity";
  EXPECT_LT(b.finalError, 0.2 * a.finalError) << "the integral removes most of it";
  EXPECT_LT(c.finalError, 1e-3) << "PD+ converges to the set point";
  EXPECT_STREQ(pd.name(), "pd");
  EXPECT_STREQ(pid.name(), "pid");
}

TEST(Controllers, FeedforwardOfAnExactModelNeedsOnlyALightPd) {
  Rig r;
  // wn = 10 rad/s: kp above the gravity stiffness of the shoulder (a softer PD lets the arm sag).
  control::Feedforward ff(r.m, control::JointGains::fromBandwidth(r.inertia, 10, 1.0));
  const auto res = r.run(ff);
  ASSERT_TRUE(res.healthy);
  EXPECT_LT(res.maxError, 1e-2);
  EXPECT_LT(res.finalError, 1e-3);
}

TEST(Controllers, LqrOnTheLinearisedErrorSystemIsStableAndTracks) {
  Rig r;
  const double wn = 25;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(12, 12);
  Q.bottomRightCorner(6, 6) *= 1.0 / (wn * wn);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(6, 6);
  for (int i = 0; i < 6; ++i) R(i, i) = 1.0 / (std::pow(wn, 4) * r.inertia[i] * r.inertia[i]);  // ~ wn per joint
  control::Lqr lqr(r.m, r.q0, Q, R);
  EXPECT_LT(lqr.closedLoopAbscissa(), 0);
  EXPECT_LT(lqr.riccatiResidual() / (1 + lqr.riccati().cwiseAbs().maxCoeff()), 1e-6);
  const auto res = r.run(lqr);
  ASSERT_TRUE(res.healthy);
  EXPECT_LT(res.maxError, 5e-2);
  EXPECT_LT(res.finalError, 1e-3);
  EXPECT_THROW(control::Lqr(r.m, r.q0, -Q, R), control::GainError);
  EXPECT_THROW(control::Lqr(r.m, r.q0, Q, Eigen::MatrixXd::Zero(6, 6)), control::GainError);
}

TEST(Tracking, ADivergedLoopStopsAndSaysWhen) {
  // PD at wn = 500 rad/s sampled every 20 ms (wn dt = 10): far outside the stable range.
  study::ControllerRunRequest req;
  req.robot = "puma560";
  req.controller = "pd";
  req.bandwidth = 500;
  req.dt = 0.02;
  const auto run = study::runController(req);
  const auto& r = run.result;
  ASSERT_TRUE(r.diverged);
  EXPECT_FALSE(r.healthy);
  EXPECT_GT(r.divergedAt, 0.0);
  EXPECT_LT(r.divergedAt, 2.0);
  EXPECT_TRUE(std::isnan(r.finalError)) << "no final error for a run that blew up";
  EXPECT_TRUE(std::isfinite(r.maxError) && r.maxError <= control::kDivergedError);
  EXPECT_TRUE(std::isfinite(r.rmsError) && std::isfinite(r.rmsTorque));
  ASSERT_FALSE(r.t.empty());
  EXPECT_LE(r.t.back(), r.divergedAt);
  for (const auto& q : r.q) EXPECT_TRUE(q.allFinite());
  // The same controller at a sane bandwidth does not.
  req.bandwidth = 25;
  req.dt = 1e-3;
  const auto sane = study::runController(req);
  EXPECT_FALSE(sane.result.diverged);
  EXPECT_TRUE(std::isfinite(sane.result.finalError));
}
