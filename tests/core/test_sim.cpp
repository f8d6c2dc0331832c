// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestRobots.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "sim/Integrator.hpp"
#include "sim/Plant.hpp"

using namespace wb;
using Eigen::VectorXd;

namespace {

const sim::Method kMethods[] = {sim::Method::Euler, sim::Method::Ode3, sim::Method::Ode4, sim::Method::Ode5};

// Error at t = 2 of a damped oscillator x'' = -x - 0.2 x' (exact solution known).
double oscillatorError(sim::Method method, double h) {
  sim::Integrator integ(method, 2);
  VectorXd x(2);
  x << 1, 0;
  auto f = [](double, const Eigen::Ref<const VectorXd>& s, Eigen::Ref<VectorXd> d) {
    d[0] = s[1];
    d[1] = -s[0] - 0.2 * s[1];
  };
  const int steps = static_cast<int>(std::lround(2.0 / h));
  for (int k = 0; k < steps; ++k) integ.step(f, k * h, h, x);
  const double wd = std::sqrt(1 - 0.01), t = 2.0;
  const double exact = std::exp(-0.1 * t) * (std::cos(wd * t) + 0.1 / wd * std::sin(wd * t));
  return std::abs(x[0] - exact);
}

double energy(const model::RobotModel& m, const VectorXd& q, const VectorXd& qd, dynamics::DynamicsWorkspace& ws) {
  Eigen::MatrixXd D(m.dof(), m.dof());
  dynamics::massMatrix(m, q, ws, D);
  kinematics::forwardKinematics(m, q, ws.kin);
  double V = 0;
  for (int l = 0; l < m.dof(); ++l)
    V -= m.links[l + 1].mass * m.gravity.dot(ws.kin.frames[l + 1].p + ws.kin.frames[l + 1].R * m.links[l + 1].com);
  return 0.5 * qd.dot(D * qd) + V;
}

// A one-joint arm with a full DC motor description.
model::RobotModel motorisedArm() {
  const auto doc = nlohmann::json::parse(R"({
    "name": "motorised", "convention": "dh", "gravity": [0, 0, -9.81],
    "joints": [{"a": 0.3, "limits": {"position": [-3, 3]},
      "link": {"mass": 2.0, "com": [-0.15, 0, 0], "inertia": [0.001, 0.02, 0.02, 0, 0, 0]},
      "motor": {"rotor_inertia": 1e-5, "gear_ratio": 50, "torque_constant": 0.05, "back_emf_constant": 0.05,
                "resistance": 2.0, "damping": 0, "stiffness": 400, "transmission_damping": 0.5}}]})");
  return model::loadRobotFromString(doc.dump(), "motorised");
}

}  // namespace

TEST(Integrators, ConvergeAtTheirOrder) {
  for (sim::Method m : kMethods) {
    const double e1 = oscillatorError(m, 0.02), e2 = oscillatorError(m, 0.01);
    const double observed = std::log2(e1 / e2);
    EXPECT_NEAR(observed, sim::orderOf(m), 0.35) << sim::methodName(m) << " errors " << e1 << ", " << e2;
  }
}

TEST(Integrators, NamesRoundTrip) {
  for (sim::Method m : kMethods) {
    sim::Method back;
    ASSERT_TRUE(sim::parseMethod(sim::methodName(m), back));
    EXPECT_EQ(back, m);
  }
  sim::Method x;
  EXPECT_FALSE(sim::parseMethod("rk45", x));
}

TEST(Plant, EnergyIsConservedToTheIntegratorsOrder) {
  const model::RobotModel m = model::loadRobot("puma560");
  dynamics::DynamicsWorkspace ws(m);
  VectorXd q0(6), qd0(6);
  q0 << 0.2, -0.5, 0.6, 0.1, 0.4, 0.0;
  qd0 << 0.5, 0.3, -0.4, 0.8, -0.6, 1.0;
  const double E0 = energy(m, q0, qd0, ws);
  for (sim::Method method : {sim::Method::Ode3, sim::Method::Ode4, sim::Method::Ode5}) {
    double drift[2];
    for (int r = 0; r < 2; ++r) {
      sim::PlantOptions opt;
      opt.method = method;
      opt.substeps = r == 0 ? 1 : 2;
      sim::Plant p(m, opt);
      p.reset(q0, qd0);
      const VectorXd zero = VectorXd::Zero(6);
      for (int k = 0; k < 200; ++k) p.step(zero, 0.005);  // 1 s, free motion under gravity
      ASSERT_TRUE(p.healthy());
      drift[r] = std::abs(energy(m, p.q(), p.qd(), ws) - E0);
    }
    EXPECT_LT(drift[0], 1e-3 * std::abs(E0) + 1e-3) << sim::methodName(method);
    if (method != sim::Method::Ode5) {  // ode5 reaches round-off before the ratio shows
      EXPECT_GT(drift[0] / drift[1], 0.5 * std::pow(2.0, sim::orderOf(method))) << sim::methodName(method);
    }
  }
}

TEST(Plant, VoltageDrivenMotorReachesTheBackEmfSpeed) {
  model::RobotModel m = motorisedArm();
  m.gravity.setZero();
  sim::PlantOptions opt;
  opt.kind = sim::PlantKind::Voltage;
  sim::Plant p(m, opt);
  p.reset(VectorXd::Zero(1), VectorXd::Zero(1));
  const VectorXd v = VectorXd::Constant(1, 10.0);
  for (int k = 0; k < 4000; ++k) p.step(v, 0.001);
  // Without load torque the current vanishes: Kb Rm qd = v.
  EXPECT_NEAR(p.qd()[0], 10.0 / (0.05 * 50), 1e-6);
}

TEST(Plant, ElasticJointHoldsUnderGravityWithTheSpringWound) {
  const model::RobotModel m = motorisedArm();
  dynamics::DynamicsWorkspace ws(m);
  sim::PlantOptions opt;
  opt.kind = sim::PlantKind::Elastic;
  sim::Plant p(m, opt);
  const VectorXd q0 = VectorXd::Constant(1, 0.3);
  p.reset(q0, VectorXd::Zero(1));
  VectorXd g(1);
  dynamics::gravityTorque(m, q0, ws, g);
  for (int k = 0; k < 1000; ++k) p.step(g, 0.001);
  EXPECT_NEAR(p.q()[0], 0.3, 1e-9);
  EXPECT_NEAR(p.motorAngle()[0] - p.q()[0], g[0] / 400.0, 1e-9);  // theta - q = g / ks
  // A torque step makes the link lag and oscillate about the motor.
  const VectorXd u = g + VectorXd::Constant(1, 2.0);
  double maxLag = 0;
  for (int k = 0; k < 200; ++k) {
    p.step(u, 0.0005);
    maxLag = std::max(maxLag, std::abs(p.motorAngle()[0] - p.q()[0] - g[0] / 400.0));
  }
  EXPECT_GT(maxLag, 1e-4);
}

TEST(Plant, RefusesWhatTheModelCannotSupport) {
  const model::RobotModel tl = model::loadRobot("twolink");  // no motor data
  sim::PlantOptions opt;
  opt.kind = sim::PlantKind::Voltage;
  try {
    sim::Plant p(tl, opt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("J1 has no motor data"), std::string::npos);
  }
  opt.kind = sim::PlantKind::Elastic;
  EXPECT_THROW(sim::Plant(model::loadRobot("puma560"), opt), std::invalid_argument);  // no stiffness given
}
