// SPDX-License-Identifier: Apache-2.0
#include "trajectory/ErrorAnalysis.hpp"

#include <cmath>
#include <stdexcept>

#include "kinematics/ForwardKinematics.hpp"

namespace wb::trajectory {

Sampled sampleAndCompare(const model::RobotModel& m, const CartesianPath& path, const JointTrajectory& traj, int samples) {
  if (samples < 2) throw std::invalid_argument("need at least 2 samples (got " + std::to_string(samples) + ")");
  Sampled s;
  const int n = m.dof();
  kinematics::KinematicsWorkspace ws(m);
  Eigen::VectorXd q(n), qd(n), qdd(n);
  double sum = 0;
  struct Worst {
    bool hit = false;
    double time = 0, value = 0;
  };
  std::vector<Worst> vel(n), acc(n);
  for (int k = 0; k < samples; ++k) {
    const double t = traj.startTime() + (traj.endTime() - traj.startTime()) * k / (samples - 1);
    traj.evaluate(t, q, qd, qdd);
    kinematics::forwardKinematics(m, q, ws, false);
    const Eigen::Vector3d x = ws.tool.p, xr = path.position(t);
    const double e = (x - xr).norm();
    s.t.push_back(t), s.q.push_back(q), s.qd.push_back(qd), s.qdd.push_back(qdd), s.x.push_back(x), s.xRef.push_back(xr);
    s.error.push_back(e);
    sum += e * e;
    if (e > s.maxError) s.maxError = e, s.timeOfMax = t;
    for (int j = 0; j < n; ++j) {
      const auto& l = m.joints[j].limits;
      auto check = [&](Worst& w, double v, double lim) {
        if (lim <= 0 || std::abs(v) <= lim) return;
        if (!w.hit) w.hit = true, w.time = t;
        w.value = std::max(w.value, std::abs(v));
      };
      check(vel[j], qd[j], l.velocity);
      check(acc[j], qdd[j], l.acceleration);
    }
  }
  s.rmsError = std::sqrt(sum / samples);
  for (int j = 0; j < n; ++j) {
    const auto& l = m.joints[j].limits;
    if (vel[j].hit) s.violations.push_back({j, m.joints[j].name, "velocity", vel[j].time, vel[j].value, l.velocity});
    if (acc[j].hit) s.violations.push_back({j, m.joints[j].name, "acceleration", acc[j].time, acc[j].value, l.acceleration});
  }
  return s;
}

}  // namespace wb::trajectory
