// SPDX-License-Identifier: Apache-2.0
// NMPC and tracking-controller step times. The NMPC's step-time distribution (p50, p99,
// p99.9, max) for every solver on the nmpc-obstacles experiment (the full-horizon MPC with
// 20 steps of 5 ms and 30 of 3.5 ms), in units of a peer measured in the same run: one Orocos
// KDL forward-dynamics solve of the RV-2F. Then the MPC's dynamics derivatives, analytic
// against central differences, and each tracking controller's median step. Wall time on
// this machine: informative, never asserted.
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "KdlChain.hpp"
#include "control/ControllerComparison.hpp"
#include "dynamics/DynamicsDerivatives.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "model/RobotLoader.hpp"
#include "nmpc/ObstacleExperiment.hpp"

using namespace wb;
using Clock = std::chrono::steady_clock;

namespace {

double medianNs(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

/// Median of 200 batches of 100 KDL forward-dynamics solves on random states [ns per solve].
double kdlForwardDynamicsNs(const model::RobotModel& m) {
  const KDL::Chain chain = bench::toKdlChain(m);
  KDL::ChainFdSolver_RNE fd(chain, KDL::Vector(m.gravity.x(), m.gravity.y(), m.gravity.z()));
  std::mt19937 rng(3);
  std::vector<KDL::JntArray> qs;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i)
      q[i] = std::uniform_real_distribution<double>(m.joints[i].limits.min, m.joints[i].limits.max)(rng);
    qs.push_back(bench::toKdl(q));
  }
  KDL::JntArray qdd(m.dof());
  KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
  std::vector<double> batches;
  std::size_t k = 0;
  for (int b = 0; b < 200; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < 100; ++i, ++k) fd.CartToJnt(qs[k & 63], qs[(k + 1) & 63], qs[(k + 2) & 63], f, qdd);
    batches.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / 100);
  }
  return medianNs(batches);
}

/// Median time of one call of f [ns], 200 batches of 50.
template <class F>
double medianCallNs(F&& f) {
  std::vector<double> batches;
  for (int b = 0; b < 200; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < 50; ++i) f();
    batches.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / 50);
  }
  return medianNs(batches);
}

void printRow(const char* kind, const std::string& horizon, const char* solver, std::vector<double> pooled, int evals,
              double kdlNs) {
  const util::Percentiles s = util::percentiles(pooled);
  std::printf("%-9s %-9s %-8s %9.1f %9.1f %9.1f %9.1f %8d %11.0fx\n", kind, horizon.c_str(), solver, s.p50 * 1e6, s.p99 * 1e6,
              s.p999 * 1e6, s.max * 1e6, evals, s.p999 * 1e9 / kdlNs);
}

}  // namespace

int main() {
  const model::RobotModel rv2f = model::loadRobot("rv2f");
  const double kdlNs = kdlForwardDynamicsNs(rv2f);
  std::printf("peer: one KDL ChainFdSolver_RNE solve of the RV-2F = %.0f ns (median)\n\n", kdlNs);
  std::printf("NMPC step time on nmpc-obstacles (RV-2F, 3.5 ms cycles, 5 repetitions pooled)\n");
  std::printf("%-9s %-9s %-8s %9s %9s %9s %9s %8s %12s\n", "obstacles", "horizon", "solver", "p50 [us]", "p99 [us]",
              "p99.9[us]", "max [us]", "evals", "p99.9/KDL-FD");
  auto pooledRuns = [](const nmpc::ObstacleExperimentOptions& o, int& evals) {
    std::vector<double> pooled;
    for (int rep = 0; rep < 5; ++rep) {
      const auto r = nmpc::runObstacleExperiment(o);
      pooled.insert(pooled.end(), r.stepSeconds.begin(), r.stepSeconds.end());
      evals = std::max(evals, r.evaluationsMax);
    }
    return pooled;
  };
  for (auto kind : {nmpc::ObstacleKind::JointBoxes, nmpc::ObstacleKind::Spheres}) {
    const char* kindName = kind == nmpc::ObstacleKind::JointBoxes ? "boxes" : "spheres";
    for (const char* h : {"none", "20ms", "90ms"})
      for (auto solver : {nmpc::Solver::Powell, nmpc::Solver::LevenbergMarquardt}) {
        nmpc::ObstacleExperimentOptions o;
        o.obstacles = kind;
        o.solver = solver;
        if (!nmpc::Horizon::parsePreset(h, o.horizon)) continue;
        int evals = 0;
        std::vector<double> pooled = pooledRuns(o, evals);  // before printRow reads evals
        printRow(kindName, h, nmpc::solverName(solver), std::move(pooled), evals, kdlNs);
      }
    // The full-horizon MPC: N decisions of h each (evals: trajectories simulated per cycle).
    for (auto [N, step] : {std::pair{20, 5e-3}, std::pair{30, 3.5e-3}}) {
      nmpc::ObstacleExperimentOptions o;
      o.obstacles = kind;
      o.solver = nmpc::Solver::Ddp;
      o.mpcSteps = N;
      o.mpcStep = step;
      int evals = 0;
      char label[32];
      std::snprintf(label, sizeof label, "%dx%gms", N, step * 1e3);
      std::vector<double> pooled = pooledRuns(o, evals);
      printRow(kindName, label, "ddp", std::move(pooled), evals, kdlNs);
    }
  }

  {  // The MPC's dynamics derivatives: analytic against central differences of forward dynamics.
    const int n = rv2f.dof();
    dynamics::DerivativesWorkspace dws(rv2f);
    dynamics::DynamicsWorkspace ws(rv2f);
    const Eigen::VectorXd q = rv2f.readyPose(), qd = Eigen::VectorXd::Constant(n, 0.3), tau = Eigen::VectorXd::Constant(n, 1.0);
    Eigen::VectorXd qdd(n), a(n), b(n), x(n);
    Eigen::MatrixXd dq(n, n), dqd(n, n), dtau(n, n);
    const double analytic =
        medianCallNs([&] { (void)dynamics::forwardDynamicsDerivatives(rv2f, q, qd, tau, {}, dws, qdd, dq, dqd, dtau); });
    const double differences = medianCallNs([&] {
      for (int j = 0; j < n; ++j)
        for (int which = 0; which < 3; ++which) {
          const Eigen::VectorXd& base = which == 0 ? q : which == 1 ? qd : tau;
          x = base;
          x[j] += 1e-6;
          (void)dynamics::forwardDynamics(rv2f, which == 0 ? x : q, which == 1 ? x : qd, which == 2 ? x : tau, {}, ws, a);
          x[j] -= 2e-6;
          (void)dynamics::forwardDynamics(rv2f, which == 0 ? x : q, which == 1 ? x : qd, which == 2 ? x : tau, {}, ws, b);
          dq(j, which) = a[0] - b[0];
        }
    });
    std::printf("\nforward-dynamics derivatives of the RV-2F (d qdd / d q, qd, tau)\n");
    std::printf("%-22s %12.0f ns %9.2fx KDL-FD\n", "analytic", analytic, analytic / kdlNs);
    std::printf("%-22s %12.0f ns %9.2fx KDL-FD  (%.1fx the analytic)\n", "central differences", differences,
                differences / kdlNs, differences / analytic);
  }

  std::printf("\ntracking controllers, median step (Puma 560 with motors, 6 joints)\n");
  const model::RobotModel puma = model::loadRobot("puma560");
  const Eigen::VectorXd q = puma.readyPose(), qd = Eigen::VectorXd::Constant(6, 0.1);
  const Eigen::VectorXd qr = (q.array() + 0.05).matrix(), qdr = Eigen::VectorXd::Constant(6, 0.2),
                        qddr = Eigen::VectorXd::Constant(6, -0.3);
  const control::JointReference ref{&qr, &qdr, &qddr};
  Eigen::VectorXd tau(6);
  std::printf("%-22s %12s %12s\n", "controller", "step [ns]", "/KDL-FD");
  for (auto& c : control::makeControllers(puma, q, 25, true)) {
    std::vector<double> batches;
    for (int b = 0; b < 200; ++b) {
      const auto t0 = Clock::now();
      for (int i = 0; i < 50; ++i) c->step(1e-3, q, qd, ref, tau);
      batches.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / 50);
    }
    const double ns = medianNs(batches);
    std::printf("%-22s %12.0f %11.3fx\n", c->name(), ns, ns / kdlNs);
  }
  return 0;
}
