// SPDX-License-Identifier: Apache-2.0
// The workbench against Orocos KDL, same robots, same run: forward kinematics, geometric
// Jacobian, inverse dynamics (Newton-Euler), mass matrix and forward dynamics.
#include <benchmark/benchmark.h>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <cstdio>
#include <random>

#include "KdlChain.hpp"
#include "RatioReporter.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"
#include "model/RobotLoader.hpp"

namespace {

using namespace wb;

struct Case {
  model::RobotModel m;
  KDL::Chain chain;
  std::vector<Eigen::VectorXd> qs;
};

Case makeCase(const std::string& name) {
  Case c{model::loadRobot(name), {}, {}};
  c.chain = bench::toKdlChain(c.m);
  std::mt19937 rng(1);
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd q(c.m.dof());
    for (int i = 0; i < c.m.dof(); ++i)
      q[i] = std::uniform_real_distribution<double>(c.m.joints[i].limits.min, c.m.joints[i].limits.max)(rng);
    c.qs.push_back(q);
  }
  return c;
}

void fkWb(benchmark::State& st, const Case* c) {
  kinematics::KinematicsWorkspace ws(c->m);
  std::size_t k = 0;
  for (auto _ : st) {
    kinematics::forwardKinematics(c->m, c->qs[k++ & 63], ws, false);
    benchmark::DoNotOptimize(ws.tool.p.data());
  }
}
void fkKdl(benchmark::State& st, const Case* c) {
  KDL::ChainFkSolverPos_recursive fk(c->chain);
  std::vector<KDL::JntArray> qs;
  for (const auto& q : c->qs) qs.push_back(bench::toKdl(q));
  KDL::Frame f;
  std::size_t k = 0;
  for (auto _ : st) {
    fk.JntToCart(qs[k++ & 63], f);
    benchmark::DoNotOptimize(f.p.data);
  }
}
void jacWb(benchmark::State& st, const Case* c) {
  kinematics::KinematicsWorkspace ws(c->m);
  Eigen::MatrixXd J(6, c->m.dof());
  std::size_t k = 0;
  for (auto _ : st) {
    kinematics::forwardKinematics(c->m, c->qs[k++ & 63], ws, false);
    kinematics::geometricJacobian(c->m, ws, J);
    benchmark::DoNotOptimize(J.data());
  }
}
void jacKdl(benchmark::State& st, const Case* c) {
  KDL::ChainJntToJacSolver solver(c->chain);
  std::vector<KDL::JntArray> qs;
  for (const auto& q : c->qs) qs.push_back(bench::toKdl(q));
  KDL::Jacobian J(c->chain.getNrOfJoints());
  std::size_t k = 0;
  for (auto _ : st) {
    solver.JntToJac(qs[k++ & 63], J);
    benchmark::DoNotOptimize(J.data.data());
  }
}

KDL::Vector gravityOf(const Case* c) { return KDL::Vector(c->m.gravity.x(), c->m.gravity.y(), c->m.gravity.z()); }
std::vector<KDL::JntArray> kdlStates(const Case* c) {
  std::vector<KDL::JntArray> qs;
  for (const auto& q : c->qs) qs.push_back(bench::toKdl(q));
  return qs;
}

void rneWb(benchmark::State& st, const Case* c) {
  dynamics::DynamicsWorkspace ws(c->m);
  Eigen::VectorXd tau(c->m.dof());
  std::size_t k = 0;
  for (auto _ : st) {
    const auto& q = c->qs[k & 63];
    dynamics::inverseDynamics(c->m, q, c->qs[(k + 1) & 63], c->qs[(k + 2) & 63], ws, tau);
    ++k;
    benchmark::DoNotOptimize(tau.data());
  }
}
void rneKdl(benchmark::State& st, const Case* c) {
  KDL::ChainIdSolver_RNE rne(c->chain, gravityOf(c));
  const auto qs = kdlStates(c);
  KDL::JntArray tau(c->m.dof());
  KDL::Wrenches f(c->chain.getNrOfSegments(), KDL::Wrench::Zero());
  std::size_t k = 0;
  for (auto _ : st) {
    rne.CartToJnt(qs[k & 63], qs[(k + 1) & 63], qs[(k + 2) & 63], f, tau);
    ++k;
    benchmark::DoNotOptimize(tau.data.data());
  }
}
void massWb(benchmark::State& st, const Case* c) {
  dynamics::DynamicsWorkspace ws(c->m);
  Eigen::MatrixXd D(c->m.dof(), c->m.dof());
  std::size_t k = 0;
  for (auto _ : st) {
    dynamics::massMatrix(c->m, c->qs[k++ & 63], ws, D);
    benchmark::DoNotOptimize(D.data());
  }
}
void massKdl(benchmark::State& st, const Case* c) {
  KDL::ChainDynParam dyn(c->chain, gravityOf(c));
  const auto qs = kdlStates(c);
  KDL::JntSpaceInertiaMatrix M(c->m.dof());
  std::size_t k = 0;
  for (auto _ : st) {
    dyn.JntToMass(qs[k++ & 63], M);
    benchmark::DoNotOptimize(M.data.data());
  }
}
void fdWb(benchmark::State& st, const Case* c) {
  dynamics::DynamicsWorkspace ws(c->m);
  const dynamics::DynamicsOptions opt;
  Eigen::VectorXd qdd(c->m.dof());
  std::size_t k = 0;
  for (auto _ : st) {
    dynamics::forwardDynamics(c->m, c->qs[k & 63], c->qs[(k + 1) & 63], c->qs[(k + 2) & 63], opt, ws, qdd);
    ++k;
    benchmark::DoNotOptimize(qdd.data());
  }
}
void fdKdl(benchmark::State& st, const Case* c) {
  KDL::ChainFdSolver_RNE fd(c->chain, gravityOf(c));
  const auto qs = kdlStates(c);
  KDL::JntArray qdd(c->m.dof());
  KDL::Wrenches f(c->chain.getNrOfSegments(), KDL::Wrench::Zero());
  std::size_t k = 0;
  for (auto _ : st) {
    fd.CartToJnt(qs[k & 63], qs[(k + 1) & 63], qs[(k + 2) & 63], f, qdd);
    ++k;
    benchmark::DoNotOptimize(qdd.data.data());
  }
}

// Both sides must compute the same numbers before their speed means anything.
double verify(const Case& c) {
  const int n = c.m.dof();
  kinematics::KinematicsWorkspace kws(c.m);
  dynamics::DynamicsWorkspace ws(c.m);
  KDL::ChainFkSolverPos_recursive fk(c.chain);
  KDL::ChainJntToJacSolver jac(c.chain);
  KDL::ChainIdSolver_RNE rne(c.chain, gravityOf(&c));
  KDL::ChainDynParam dyn(c.chain, gravityOf(&c));
  KDL::ChainFdSolver_RNE fdk(c.chain, gravityOf(&c));
  KDL::Wrenches f(c.chain.getNrOfSegments(), KDL::Wrench::Zero());
  Eigen::MatrixXd J(6, n), D(n, n);
  Eigen::VectorXd tau(n), qdd(n);
  double worst = 0;
  for (std::size_t k = 0; k < c.qs.size(); ++k) {
    const Eigen::VectorXd &q = c.qs[k], &qd = c.qs[(k + 1) & 63], &a = c.qs[(k + 2) & 63];
    const KDL::JntArray kq = bench::toKdl(q), kqd = bench::toKdl(qd), ka = bench::toKdl(a);
    kinematics::forwardKinematics(c.m, q, kws, false);
    kinematics::geometricJacobian(c.m, kws, J);
    KDL::Frame F;
    fk.JntToCart(kq, F);
    for (int r = 0; r < 3; ++r) worst = std::max(worst, std::abs(F.p(r) - kws.tool.p[r]));
    KDL::Jacobian Jk(n);
    jac.JntToJac(kq, Jk);
    worst = std::max(worst, (Jk.data - J).cwiseAbs().maxCoeff());
    dynamics::inverseDynamics(c.m, q, qd, a, ws, tau);
    KDL::JntArray tk(n);
    rne.CartToJnt(kq, kqd, ka, f, tk);
    worst = std::max(worst, (tk.data - tau).cwiseAbs().maxCoeff() / std::max(1.0, tau.cwiseAbs().maxCoeff()));
    dynamics::massMatrix(c.m, q, ws, D);
    KDL::JntSpaceInertiaMatrix Mk(n);
    dyn.JntToMass(kq, Mk);
    worst = std::max(worst, (Mk.data - D).cwiseAbs().maxCoeff());
    dynamics::forwardDynamics(c.m, q, qd, a, {}, ws, qdd);
    KDL::JntArray qk(n);
    fdk.CartToJnt(kq, kqd, ka, f, qk);
    worst = std::max(worst, (qk.data - qdd).cwiseAbs().maxCoeff() / std::max(1.0, qdd.cwiseAbs().maxCoeff()));
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  static std::vector<Case> cases;
  for (const char* r : {"puma560", "rv2f"}) cases.push_back(makeCase(r));
  for (const auto& c : cases) {
    const double worst = verify(c);
    std::printf("%s: largest (relative) difference to KDL over FK, Jacobian, RNE, M, FD: %.2e\n", c.m.name.c_str(), worst);
    if (worst > 1e-9) {
      std::fprintf(stderr, "bench_vs_kdl: %s disagrees with KDL; timings would be meaningless\n", c.m.name.c_str());
      return 1;
    }
  }
  for (const auto& c : cases) {
    const std::string n = c.m.name;
    benchmark::RegisterBenchmark(("fk/" + n + "/wb").c_str(), fkWb, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("fk/" + n + "/kdl").c_str(), fkKdl, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("jacobian/" + n + "/wb").c_str(), jacWb, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("jacobian/" + n + "/kdl").c_str(), jacKdl, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("rne/" + n + "/wb").c_str(), rneWb, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("rne/" + n + "/kdl").c_str(), rneKdl, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("mass_matrix/" + n + "/wb").c_str(), massWb, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("mass_matrix/" + n + "/kdl").c_str(), massKdl, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("forward_dynamics/" + n + "/wb").c_str(), fdWb, &c)->MinWarmUpTime(0.05);
    benchmark::RegisterBenchmark(("forward_dynamics/" + n + "/kdl").c_str(), fdKdl, &c)->MinWarmUpTime(0.05);
  }
  benchmark::Initialize(&argc, argv);
  wb::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
