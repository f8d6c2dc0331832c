// SPDX-License-Identifier: Apache-2.0
#include "control/Gains.hpp"

#include <cmath>
#include <sstream>

namespace wb::control {

JointGains JointGains::uniform(int n, double kp, double kd, double ki) {
  JointGains g;
  g.kp = Eigen::VectorXd::Constant(n, kp);
  g.kd = Eigen::VectorXd::Constant(n, kd);
  g.ki = Eigen::VectorXd::Constant(n, ki);
  return g;
}

JointGains JointGains::fromBandwidth(const Eigen::VectorXd& inertia, double wn, double zeta) {
  JointGains g;
  g.kp = inertia * (wn * wn);
  g.kd = inertia * (2 * zeta * wn);
  g.ki = Eigen::VectorXd::Zero(inertia.size());
  return g;
}

void checkGains(const JointGains& g, int n, const Eigen::VectorXd& inertia, const std::string& what) {
  auto fail = [&](int j, const std::string& why) {
    std::ostringstream s;
    s << what << ": joint " << (j + 1) << ": " << why;
    throw GainError(s.str());
  };
  if (g.kp.size() != n || g.kd.size() != n || (g.ki.size() != 0 && g.ki.size() != n)) {
    std::ostringstream s;
    s << what << ": expected " << n << " gains per kind (kp " << g.kp.size() << ", kd " << g.kd.size() << ", ki " << g.ki.size()
      << ")";
    throw GainError(s.str());
  }
  for (int j = 0; j < n; ++j) {
    const double ki = g.ki.size() ? g.ki[j] : 0.0;
    if (!std::isfinite(g.kp[j]) || !std::isfinite(g.kd[j]) || !std::isfinite(ki)) fail(j, "gain is not a finite number");
    if (!(g.kp[j] > 0)) fail(j, "kp must be > 0 (got " + std::to_string(g.kp[j]) + ")");
    if (!(g.kd[j] > 0)) fail(j, "kd must be > 0 (got " + std::to_string(g.kd[j]) + ")");
    if (ki < 0) fail(j, "ki must be >= 0 (got " + std::to_string(ki) + ")");
    const double m = inertia.size() == n ? inertia[j] : 1.0;
    if (ki > 0 && !(g.kd[j] * g.kp[j] > m * ki)) {
      std::ostringstream s;
      s << "unstable PID: Routh-Hurwitz needs kd*kp > m*ki, got " << g.kd[j] << "*" << g.kp[j] << " = " << g.kd[j] * g.kp[j]
        << " <= " << m << "*" << ki << " = " << m * ki;
      fail(j, s.str());
    }
  }
}

}  // namespace wb::control
