// SPDX-License-Identifier: Apache-2.0
#include "sim/IntegratorComparison.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/NewtonEuler.hpp"

namespace wb::sim {
namespace {

// Integrate the scenario with `method` at step h; record q every `every` steps.
std::vector<Eigen::VectorXd> run(const model::RobotModel& m, Method method, double horizon, double h, int every,
                                 long& evaluations, double& seconds) {
  const int n = m.dof();
  dynamics::DynamicsWorkspace ws(m);
  const dynamics::DynamicsOptions opt;
  Eigen::VectorXd x(2 * n), tau(n), qdd(n);
  x.head(n) = m.homeConfiguration();
  for (int i = 0; i < n; ++i) x[n + i] = (i % 2 ? -0.5 : 0.5);
  dynamics::gravityTorque(m, x.head(n), ws, tau);
  Integrator integ(method, 2 * n);
  long evals = 0;
  auto f = [&](double, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> d) {
    ++evals;
    d.head(n) = s.tail(n);
    dynamics::forwardDynamics(m, s.head(n), s.tail(n), tau, opt, ws, qdd);
    d.tail(n) = qdd;
  };
  const long steps = std::lround(horizon / h);
  std::vector<Eigen::VectorXd> samples;
  samples.reserve(steps / every + 1);
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    integ.step(f, k * h, h, x);
    if ((k + 1) % every == 0) samples.push_back(x.head(n));
  }
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  evaluations = evals;
  return samples;
}

}  // namespace

IntegratorComparison compareIntegrators(const model::RobotModel& m, double horizon, double step, double referenceStep) {
  if (!(horizon > 0) || !(step > 0) || !(referenceStep > 0))
    throw std::invalid_argument("horizon, step and reference step must be positive");
  const double ratio = step / referenceStep;
  if (std::abs(ratio - std::lround(ratio)) > 1e-9 || std::lround(ratio) < 1)
    throw std::invalid_argument("the step must be a whole multiple of the reference step");
  if (std::abs(horizon / step - std::lround(horizon / step)) > 1e-9)
    throw std::invalid_argument("the step must divide the horizon");
  IntegratorComparison out;
  out.horizon = horizon, out.step = step, out.referenceStep = referenceStep;
  long refEvals = 0;
  double refSeconds = 0;
  const auto ref = run(m, Method::Ode5, horizon, referenceStep, static_cast<int>(std::lround(ratio)), refEvals, refSeconds);
  for (Method method : {Method::Euler, Method::Ode3, Method::Ode4, Method::Ode5}) {
    IntegratorRun r;
    r.method = method;
    const auto got = run(m, method, horizon, step, 1, r.evaluations, r.seconds);
    double sum = 0;
    long count = 0;
    for (std::size_t k = 0; k < got.size() && k < ref.size(); ++k) {
      const Eigen::VectorXd e = got[k] - ref[k];
      r.maxError = std::max(r.maxError, e.cwiseAbs().maxCoeff());
      sum += e.squaredNorm();
      count += e.size();
    }
    r.rmsError = count ? std::sqrt(sum / count) : 0.0;
    out.runs.push_back(r);
  }
  return out;
}

}  // namespace wb::sim
