// SPDX-License-Identifier: Apache-2.0
// The full-horizon MPC (DDP on the arm): its step derivatives against central differences of
// its own rollout (servo and torque models, several robots), its cost gradients against
// differences of its cost near boxes and spheres, closed-loop tracking on its own model, the
// thesis's obstacle experiment (never inside, back at the goal within 1e-3 rad, tracking no
// worse than Levenberg-Marquardt), the horizon experiment (the long horizon no longer weaker),
// determinism, and no allocation per cycle.
#include <gtest/gtest.h>

#include <random>

#include "CountingAllocator.hpp"
#include "TestRobots.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "nmpc/ArmMpc.hpp"
#include "nmpc/HorizonExperiment.hpp"
#include "nmpc/Nmpc.hpp"
#include "nmpc/NmpcMotion.hpp"
#include "nmpc/ObstacleExperiment.hpp"
#include "trajectory/JointTrajectory.hpp"

using namespace wb;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

std::shared_ptr<const trajectory::JointTrajectory> move(const VectorXd& a, const VectorXd& b, double T) {
  trajectory::Knots k;
  k.t = {0.0, T};
  k.q = {a, b};
  k.qd = k.qdd = {VectorXd::Zero(a.size()), VectorXd::Zero(a.size())};
  return trajectory::approximate(trajectory::Method::Ptp5, k);
}

double relativeError(const MatrixXd& a, const MatrixXd& b) {
  const double scale = std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()});
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

/// Central differences of the problem's own dynamics().
void differences(nmpc::ArmMpcProblem& p, const VectorXd& x, const VectorXd& u, MatrixXd& fx, MatrixXd& fu, double h = 1e-6) {
  VectorXd a(x.size()), b(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    VectorXd xp = x, xm = x;
    xp[i] += h, xm[i] -= h;
    p.dynamics(0, xp, u, a);
    p.dynamics(0, xm, u, b);
    fx.col(i) = (a - b) / (2 * h);
  }
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    VectorXd up = u, um = u;
    up[i] += h, um[i] -= h;
    p.dynamics(0, x, up, a);
    p.dynamics(0, x, um, b);
    fu.col(i) = (a - b) / (2 * h);
  }
}

}  // namespace

TEST(ArmMpc, StepDerivativesMatchDifferencesOfTheRollout) {
  std::mt19937 rng(7);
  for (const auto& name : test::shippedRobots())
    for (auto control : {nmpc::ArmControl::ServoTarget, nmpc::ArmControl::Torque}) {
      const auto m = std::make_shared<const model::RobotModel>(model::loadRobot(name));
      const int n = m->dof();
      nmpc::ArmMpcOptions o;
      o.control = control;
      o.step = 0.005;
      o.maxSubstep = 0.002;  // three substeps: the chain rule across them is exercised
      nmpc::ArmMpcProblem p(*m, o, {}, {});
      const test::State s = test::randomState(*m, rng);
      VectorXd x(2 * n), u(n), tau(n);
      x << s.q, s.qd;
      dynamics::DynamicsWorkspace ws(*m);
      dynamics::inverseDynamics(*m, s.q, s.qd, s.qdd, ws, tau);
      u = control == nmpc::ArmControl::Torque ? tau : VectorXd(s.q + 0.1 * s.qdd);
      MatrixXd fx(2 * n, 2 * n), fu(2 * n, n), dx(2 * n, 2 * n), du(2 * n, n);
      p.dynamicsDerivatives(0, x, u, fx, fu);
      differences(p, x, u, dx, du);
      const char* kind = control == nmpc::ArmControl::Torque ? " torque" : " servo";
      EXPECT_LT(relativeError(fx, dx), 1e-6) << name << kind;
      EXPECT_LT(relativeError(fu, du), 1e-6) << name << kind;
    }
}

TEST(ArmMpc, CostGradientsMatchDifferencesNearBoxesAndSpheres) {
  const auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const int n = m->dof();
  const VectorXd q0 = m->readyPose();
  for (auto term : {nmpc::BoxTerm::Compact, nmpc::BoxTerm::Thesis}) {
    nmpc::ArmMpcOptions o;
    o.obstacles.boxTerm = term;
    nmpc::JointBox b;
    b.centre = q0;
    b.centre[0] += 0.1;
    b.halfSize = VectorXd::Constant(n, 3.0);
    b.halfSize[0] = b.halfSize[1] = 0.12;
    const Eigen::Vector3d tool = kinematics::toolPose(*m, q0).p;
    nmpc::ArmMpcProblem p(*m, o, {b}, {nmpc::Sphere{tool + Eigen::Vector3d(0.05, 0.0, 0.02), 0.03}});
    p.setReference(*move(q0, q0, 1.0), 0.0);
    VectorXd x(2 * n), u = q0;
    x << q0, VectorXd::Constant(n, 0.3);
    x[0] += 0.02, x[n + 2] = 20.0;  // over joint 3's velocity limit: that term too
    u[1] += 0.05;
    ASSERT_GT(p.obstacleCost(x.head(n)), 0) << "the test state is near both obstacles";
    VectorXd lx(2 * n), lu(n);
    MatrixXd lxx(2 * n, 2 * n), luu(n, n), lux(n, 2 * n);
    p.runningCost(3, x, u, &lx, &lu, &lxx, &luu, &lux);
    const double h = 1e-6;
    for (int i = 0; i < 2 * n; ++i) {
      VectorXd xp = x, xm = x;
      xp[i] += h, xm[i] -= h;
      const double d = (p.runningCost(3, xp, u, nullptr, nullptr, nullptr, nullptr, nullptr) -
                        p.runningCost(3, xm, u, nullptr, nullptr, nullptr, nullptr, nullptr)) / (2 * h);
      EXPECT_NEAR(lx[i], d, 1e-5 * std::max(1.0, std::abs(d))) << nmpc::boxTermName(term) << " x" << i;
    }
    for (int i = 0; i < n; ++i) {
      VectorXd up = u, um = u;
      up[i] += h, um[i] -= h;
      const double d = (p.runningCost(3, x, up, nullptr, nullptr, nullptr, nullptr, nullptr) -
                        p.runningCost(3, x, um, nullptr, nullptr, nullptr, nullptr, nullptr)) / (2 * h);
      EXPECT_NEAR(lu[i], d, 1e-5 * std::max(1.0, std::abs(d))) << " u" << i;
    }
  }
}

TEST(ArmMpc, TracksOnItsOwnModelAndIsDeterministicWithoutAllocating) {
  ASSERT_TRUE(test::counterCounts());
  const auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const int n = m->dof();
  const VectorXd a = m->readyPose();
  VectorXd b = a;
  b.head(3) += Eigen::Vector3d(0.8, -0.4, 0.5);
  const auto ref = move(a, b, 1.0);
  auto run = [&](bool countAllocations) {
    nmpc::ArmMpc mpc(*m, nmpc::ArmMpcOptions{}, {}, {});
    nmpc::ArmMpcOptions po;
    po.steps = 1;
    po.step = 0.0035;
    nmpc::ArmMpcProblem plant(*m, po, {}, {});
    VectorXd x(2 * n), next(2 * n), u(n), q(n), qd(n), rq(n), rv(n), ra(n);
    x << a, VectorXd::Zero(n);
    double worst = 0;
    long allocations = 0;
    for (int c = 0; c < 400; ++c) {
      const double t = c * 0.0035;
      q = x.head(n), qd = x.tail(n);
      test::AllocationCheck check;
      mpc.solve(*ref, t, q, qd, u);
      if (c > 0) allocations += check.count();
      plant.dynamics(0, x, u, next);
      x = next;
      ref->evaluate(t + 0.0035, rq, rv, ra);
      worst = std::max(worst, (x.head(n) - rq).cwiseAbs().maxCoeff());
    }
    if (countAllocations) {
      EXPECT_EQ(allocations, 0) << "a cycle allocates nothing";
    }
    return std::make_pair(worst, x);
  };
  const auto [worst, end] = run(true);
  EXPECT_LT(worst, 2e-3) << "follows a 0.8 rad move in 1 s on its own model";
  EXPECT_LT((end.head(n) - b).cwiseAbs().maxCoeff(), 1e-4) << "and ends on the goal";
  const auto [worst2, end2] = run(false);
  EXPECT_EQ(end, end2) << "deterministic";
}

// Closed-loop experiments: in the suites the sanitizer leg leaves out (minutes under ASan).
TEST(NmpcObstacles, TheFullHorizonMpcPassesThemAndReturnsToThePath) {
  nmpc::ObstacleExperimentOptions o;
  o.solver = nmpc::Solver::LevenbergMarquardt;
  const auto lmBoxes = nmpc::runObstacleExperiment(o);
  o.obstacles = nmpc::ObstacleKind::Spheres;
  const auto lmSpheres = nmpc::runObstacleExperiment(o);
  o.solver = nmpc::Solver::Ddp;
  for (auto kind : {nmpc::ObstacleKind::JointBoxes, nmpc::ObstacleKind::Spheres})
    for (const char* h : {"none", "20ms", "90ms"}) {
      o.obstacles = kind;
      ASSERT_TRUE(nmpc::Horizon::parsePreset(h, o.horizon));
      const auto r = nmpc::runObstacleExperiment(o);
      const std::string name =
          std::string(kind == nmpc::ObstacleKind::JointBoxes ? "boxes" : "spheres") + " horizon " + h;
      ASSERT_FALSE(r.stopped) << name;
      ASSERT_EQ(r.minDistance.size(), 2u);
      EXPECT_GT(r.minDistance[0], 0) << name << ": never inside obstacle 1";
      EXPECT_GT(r.minDistance[1], 0) << name << ": never inside obstacle 2";
      EXPECT_GT(r.maxDeviation, 0.05) << name << ": it goes round them";
      EXPECT_LE(r.finalError, 1e-3) << name << ": and ends at the goal";
      if (std::string(h) == "none") {
        const auto& lm = kind == nmpc::ObstacleKind::JointBoxes ? lmBoxes : lmSpheres;
        EXPECT_LE(r.rmsTrackingError, lm.rmsTrackingError) << name << ": tracks no worse than Levenberg-Marquardt";
        EXPECT_LE(r.maxTrackingError, lm.maxTrackingError) << name;
        const auto again = nmpc::runObstacleExperiment(o);
        ASSERT_EQ(again.samples.size(), r.samples.size());
        EXPECT_EQ(again.samples.back().q, r.samples.back().q) << "deterministic in virtual time";
      }
    }
}

TEST(NmpcHorizons, TheFullHorizonMpcsLongHorizonIsNoLongerWeaker) {
  // The thesis's NMPC holds one target over the horizon, so 90 ms in 30 ms steps weakens its
  // action (NmpcHorizons). With a decision every 5 ms over the same 90 ms the long horizon
  // tracks better than the thesis NMPC's short one, and far better than its long one.
  nmpc::HorizonExperimentOptions o;
  o.solver = nmpc::Solver::LevenbergMarquardt;
  const auto held = nmpc::runHorizonExperiment(o);
  o.solver = nmpc::Solver::Ddp;
  const auto runs = nmpc::runHorizonExperiment(o);
  ASSERT_EQ(runs.size(), 4u);
  ASSERT_EQ(held.size(), 4u);
  for (std::size_t i = 0; i < runs.size(); i += 2) {
    const auto& s = runs[i];
    const auto& l = runs[i + 1];
    ASSERT_EQ(l.preset, "90ms");
    EXPECT_TRUE(s.result.healthy && l.result.healthy) << s.robot;
    EXPECT_LT(s.result.rmsError, 1e-3) << s.robot;
    EXPECT_LT(l.result.rmsError, 1e-3) << s.robot << ": 90 ms follows the sweep";
    EXPECT_LT(l.result.rmsError, held[i + 1].result.rmsError / 10) << s.robot << ": ten times the held target's 90 ms";
    EXPECT_LT(l.result.rmsError, held[i].result.rmsError) << s.robot << ": better than the thesis NMPC's 20 ms";
    EXPECT_LT(l.result.finalError, 1e-3) << s.robot;
  }
}

TEST(ArmMpc, TheNmpcWithDdpStepsWithoutAllocating) {
  ASSERT_TRUE(test::counterCounts());
  auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const VectorXd a = m->readyPose();
  VectorXd b = a;
  b[0] += 0.5;
  nmpc::NmpcOptions o;
  o.solver = nmpc::Solver::Ddp;
  o.budget = 1e-12;  // always expired: the deadline path, one iteration a step
  o.sphereCapacity = 4;
  nmpc::Nmpc nmpc(m, move(a, b, 1.0), {}, {}, o);
  ASSERT_NE(nmpc.mpc(), nullptr);
  VectorXd q = a, qd = VectorXd::Zero(6), p(6);
  nmpc.solve(0.0, q, qd, p);
  const nmpc::Sphere s{kinematics::toolPose(*m, a).p + Eigen::Vector3d(0.0, 0.05, 0.0), 0.03};
  test::AllocationCheck check;
  for (int c = 1; c < 50; ++c) {
    nmpc.setSpheres(&s, 1);
    nmpc.solve(c * 0.0035, q, qd, p);
    q = p;  // anything plausible
  }
  EXPECT_EQ(check.count(), 0);
  EXPECT_LE(nmpc.last().iterations, 1);
  EXPECT_TRUE(nmpc.last().stoppedByDeadline || nmpc.last().iterations == 0);
  EXPECT_EQ(nmpc.mpc()->problem().sphereCount(), 1) << "the fed sphere is in the MPC's cost";
  EXPECT_TRUE(p.allFinite());
}

TEST(ArmSegments, ClearanceGradientMatchesDifferencesOnEveryRobot) {
  std::mt19937 rng(11);
  for (const auto& name : test::shippedRobots()) {
    const auto m = std::make_shared<const model::RobotModel>(model::loadRobot(name));
    const int n = m->dof();
    nmpc::ArmSegments arm(*m);
    for (int trial = 0; trial < 5; ++trial) {
      const VectorXd q = test::randomConfiguration(*m, rng);
      arm.update(q);
      // A sphere beside a random segment's middle, so its nearest point is inside the segment
      // for some segments and at an end for others.
      const int pick = static_cast<int>(rng() % static_cast<unsigned>(arm.count()));
      const Eigen::Vector3d mid = 0.5 * (kinematics::toolPose(*m, q).p + m->base.p);
      const nmpc::Sphere s{mid + Eigen::Vector3d(0.07, -0.05, 0.04) * (1 + pick % 3), 0.02};
      VectorXd g(n);
      for (int i = 0; i < arm.count(); ++i) {
        arm.update(q);
        arm.clearanceGradient(s, i, g);
        VectorXd d(n);
        for (int j = 0; j < n; ++j) {
          VectorXd p = q, mm = q;
          p[j] += 1e-7, mm[j] -= 1e-7;
          arm.update(p);
          const double cp = arm.clearance(s, i);
          arm.update(mm);
          d[j] = (cp - arm.clearance(s, i)) / 2e-7;
        }
        EXPECT_LT((g - d).cwiseAbs().maxCoeff(), 1e-6) << name << " segment " << i << "\n" << g.transpose() << "\n" << d.transpose();
      }
    }
  }
}

TEST(ArmMpc, OnTheEngineItPublishesItsPlanFromTheMeasuredTool) {
  ASSERT_TRUE(test::counterCounts());
  auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const VectorXd a = m->readyPose();
  VectorXd b = a;
  b[0] += 0.6;
  nmpc::NmpcMotionOptions o;
  o.nmpc.solver = nmpc::Solver::Ddp;
  o.budgetShare = 0;
  o.plan = std::make_shared<nmpc::PlannedPathFeed>();
  nmpc::NmpcMotion motion(m, move(a, b, 1.0), {}, {}, o);
  VectorXd q = a, qd = VectorXd::Zero(6), last = a, qRef(6), qCmd(6);
  engine::MotionInput in;
  in.dt = 0.0035, in.q = &q, in.qd = &qd, in.lastCommand = &last;
  motion.start(in);
  motion.step(in, qRef, qCmd);
  nmpc::PlannedPath p;
  ASSERT_TRUE(o.plan->read(p));
  ASSERT_EQ(p.count, 21) << "20 steps and the measured state";
  const Eigen::Vector3d tool = kinematics::toolPose(*m, q).p;
  EXPECT_LT((Eigen::Vector3d(p.points[0][0], p.points[0][1], p.points[0][2]) - tool).norm(), 1e-12);
  EXPECT_GT((Eigen::Vector3d(p.points[20][0], p.points[20][1], p.points[20][2]) - tool).norm(), 1e-4) << "it plans to move";
  test::AllocationCheck check;
  for (int c = 1; c < 30; ++c) {
    in.t = c * in.dt;
    motion.step(in, qRef, qCmd);
    q = qCmd;
  }
  EXPECT_EQ(check.count(), 0) << "the engine's step with its plan allocates nothing";
  EXPECT_TRUE(o.plan->read(p));
}
