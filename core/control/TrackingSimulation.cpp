// SPDX-License-Identifier: Apache-2.0
#include "control/TrackingSimulation.hpp"

#include <cmath>
#include <limits>

namespace wb::control {

TrackingResult simulateTracking(const model::RobotModel& m, TorqueController& c, const trajectory::JointTrajectory& ref,
                                double duration, const TrackingOptions& opt, const Eigen::VectorXd* q0) {
  const int n = m.dof();
  sim::Plant plant(m, opt.plant);
  Eigen::VectorXd qr(n), qdr(n), qddr(n), tau = Eigen::VectorXd::Zero(n);
  ref.evaluate(ref.startTime(), qr, qdr, qddr);
  plant.reset(q0 ? *q0 : qr, Eigen::VectorXd::Zero(n));
  c.reset();
  TrackingResult r;
  const JointReference jr{&qr, &qdr, &qddr};
  const long steps = static_cast<long>(std::llround(duration / opt.dt));
  double sumE2 = 0, sumT2 = 0;
  long errorSamples = 0, torqueSamples = 0;
  Eigen::VectorXd q(n), qd(n);
  auto diverge = [&](double t) {
    r.diverged = true;
    r.healthy = false;
    r.divergedAt = t;
    r.finalError = std::numeric_limits<double>::quiet_NaN();
  };
  for (long k = 0; k <= steps; ++k) {
    const double t = k * opt.dt;
    ref.evaluate(ref.startTime() + t, qr, qdr, qddr);
    q = plant.q();
    qd = plant.qd();
    const double e = (qr - q).cwiseAbs().maxCoeff();
    // Stop at the first sign of a blow-up: the numbers after it say nothing about the controller.
    if (!std::isfinite(e) || e > kDivergedError || !qd.allFinite() || qd.cwiseAbs().maxCoeff() > kDivergedVelocity) {
      diverge(t);
      break;
    }
    r.maxError = std::max(r.maxError, e);
    sumE2 += (qr - q).squaredNorm();
    ++errorSamples;
    if (k == steps) {
      r.finalError = e;
      break;
    }
    if ((k & 63) == 0) {
      if (opt.progress) opt.progress->store(static_cast<double>(k) / static_cast<double>(steps));
      if (opt.cancel && opt.cancel->load()) {
        r.cancelled = true;
        r.finalError = e;
        break;
      }
    }
    c.step(opt.dt, q, qd, jr, tau);
    if (!tau.allFinite()) {
      diverge(t);
      break;
    }
    sumT2 += tau.squaredNorm();
    ++torqueSamples;
    if (k % std::max(1, opt.recordEvery) == 0) {
      r.t.push_back(t);
      r.q.push_back(q);
      r.qRef.push_back(qr);
      r.tau.push_back(tau);
    }
    plant.step(tau, opt.dt);
    if (!plant.healthy()) {
      diverge(t + opt.dt);  // the plant kept its last finite state: the step to t + dt blew up
      break;
    }
  }
  if (opt.progress) opt.progress->store(1.0);
  // Over the samples actually taken: a run stopped early is not diluted by steps it never made.
  r.rmsError = std::sqrt(sumE2 / (static_cast<double>(std::max<long>(errorSamples, 1)) * n));
  r.rmsTorque = std::sqrt(sumT2 / (static_cast<double>(std::max<long>(torqueSamples, 1)) * n));
  return r;
}

}  // namespace wb::control
