// Forward kinematics and the geometric Jacobian: the workbench against Orocos KDL.
#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "KdlChain.hpp"
#include "RatioReporter.hpp"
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
    kinematics::forwardKinematics(c->m, c->qs[k++ & 63], ws);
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
    kinematics::forwardKinematics(c->m, c->qs[k++ & 63], ws);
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

}  // namespace

int main(int argc, char** argv) {
  static std::vector<Case> cases;
  for (const char* r : {"rv2f", "puma560", "stanford"}) cases.push_back(makeCase(r));
  for (const auto& c : cases) {
    const std::string n = c.m.name;
    benchmark::RegisterBenchmark(("fk/" + n + "/wb").c_str(), fkWb, &c);
    benchmark::RegisterBenchmark(("fk/" + n + "/kdl").c_str(), fkKdl, &c);
    benchmark::RegisterBenchmark(("jacobian/" + n + "/wb").c_str(), jacWb, &c);
    benchmark::RegisterBenchmark(("jacobian/" + n + "/kdl").c_str(), jacKdl, &c);
  }
  benchmark::Initialize(&argc, argv);
  wb::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
