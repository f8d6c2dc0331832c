// SPDX-License-Identifier: Apache-2.0
#include "trajectory/Knots.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "kinematics/BiasAcceleration.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/InverseKinematics.hpp"
#include "kinematics/Jacobian.hpp"
#include "kinematics/Singularity.hpp"

namespace wb::trajectory {

const char* placementName(KnotPlacement p) { return p == KnotPlacement::Time ? "time" : "curvature"; }
bool parsePlacement(const std::string& s, KnotPlacement& out) {
  if (s == "time") out = KnotPlacement::Time;
  else if (s == "curvature") out = KnotPlacement::Curvature;
  else return false;
  return true;
}

std::vector<double> knotTimes(const CartesianPath& path, int count, KnotPlacement placement, std::vector<std::string>* warnings) {
  if (count < 2) throw std::invalid_argument("need at least 2 knots (got " + std::to_string(count) + ")");
  const double T = path.duration();
  std::vector<double> t(count);
  for (int k = 0; k < count; ++k) t[k] = T * k / (count - 1);
  if (placement == KnotPlacement::Time) return t;
  // Cumulative turning angle K(t) = integral of kappa |x'| dt (trapezoid, fine grid), inverted.
  const int grid = 4000;
  std::vector<double> K(grid + 1, 0.0);
  double prev = path.curvature(0) * path.velocity(0).norm();
  for (int i = 1; i <= grid; ++i) {
    const double ti = T * i / grid;
    const double cur = path.curvature(ti) * path.velocity(ti).norm();
    K[i] = K[i - 1] + 0.5 * (prev + cur) * T / grid;
    prev = cur;
  }
  if (K[grid] < 1e-9) {
    if (warnings) warnings->push_back(path.kind() + " has no curvature: knots placed uniformly in time");
    return t;
  }
  for (int k = 1; k < count - 1; ++k) {
    const double target = K[grid] * k / (count - 1);
    const int i = static_cast<int>(std::lower_bound(K.begin(), K.end(), target) - K.begin());
    const double f = (target - K[i - 1]) / std::max(K[i] - K[i - 1], 1e-300);
    t[k] = T * (i - 1 + f) / grid;
  }
  return t;
}

Knots solveKnots(const model::RobotModel& m, const CartesianPath& path, const Eigen::Matrix3d& R, int count,
                 KnotPlacement placement, const Eigen::VectorXd& seed) {
  Knots out;
  out.warnings = path.warnings();
  out.t = knotTimes(path, count, placement, &out.warnings);
  auto targetAt = [&](int k) {
    math::Transform target;
    target.R = R;
    target.p = path.position(out.t[k]);
    return target;
  };
  auto unreachable = [&](int k, const std::string& why) {
    std::ostringstream os;
    os.precision(4);
    const Eigen::Vector3d p = targetAt(k).p;
    os << "knot " << k + 1 << " of " << count << " (t = " << out.t[k] << " s, x = [" << p.x() << ", " << p.y() << ", " << p.z()
       << "] m) is out of reach of " << m.name << ": " << why;
    return TrajectoryError(os.str());
  };
  // Follow the path from each solution at the first knot, always taking the solution nearest the
  // previous knot's; keep the branch whose largest joint step is smallest (no flips mid-path).
  const kinematics::IkResult first = kinematics::solveIk(m, targetAt(0), seed);
  if (!first.reachable) throw unreachable(0, first.message);
  std::vector<Eigen::VectorXd> best;
  double bestStep = std::numeric_limits<double>::infinity();
  std::string lastFailure;
  int failedKnot = 0;
  for (const auto& start : first.solutions) {
    std::vector<Eigen::VectorXd> qs{start.q};
    double worstStep = 0;
    bool ok = true;
    for (int k = 1; k < count && ok; ++k) {
      const kinematics::IkResult ik = kinematics::solveIk(m, targetAt(k), qs.back());
      if (!ik.reachable) {
        ok = false;
        if (k >= failedKnot) failedKnot = k, lastFailure = ik.message;
        break;
      }
      worstStep = std::max(worstStep, (ik.solutions.front().q - qs.back()).cwiseAbs().maxCoeff());
      qs.push_back(ik.solutions.front().q);
    }
    if (ok && worstStep < bestStep - 1e-12) best = qs, bestStep = worstStep;
  }
  if (best.empty()) throw unreachable(failedKnot, lastFailure);

  kinematics::KinematicsWorkspace ws(m);
  Eigen::MatrixXd J(6, m.dof());
  for (int k = 0; k < count; ++k) {
    const double t = out.t[k];
    const Eigen::VectorXd& q = best[k];
    kinematics::forwardKinematics(m, q, ws);
    kinematics::geometricJacobian(m, ws, J);
    const Eigen::MatrixXd Jp = kinematics::dampedPseudoInverse(J);
    Eigen::Matrix<double, 6, 1> xd, xdd;
    xd << path.velocity(t), Eigen::Vector3d::Zero();  // constant orientation
    const Eigen::VectorXd qd = Jp * xd;
    xdd << path.acceleration(t), Eigen::Vector3d::Zero();
    out.x.push_back(targetAt(k).p);
    out.q.push_back(q);
    out.qd.push_back(qd);
    out.qdd.push_back(Jp * (xdd - kinematics::toolBiasAcceleration(m, ws, qd)));
  }
  return out;
}

}  // namespace wb::trajectory
