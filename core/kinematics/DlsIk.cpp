// SPDX-License-Identifier: Apache-2.0
#include "kinematics/DlsIk.hpp"

#include <Eigen/Cholesky>
#include <random>

#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"
#include "math/Rotation.hpp"

namespace wb::kinematics {
namespace {

Eigen::Matrix<double, 6, 1> poseError(const math::Transform& target, const math::Transform& got) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.p - got.p;
  e.tail<3>() = math::rotationLog(target.R * got.R.transpose());
  return e;
}

struct Attempt {
  Eigen::VectorXd q;
  double pos = 0, rot = 0;
};

Attempt descend(const model::RobotModel& m, const math::Transform& target, Eigen::VectorXd q, bool flange, const DlsOptions& opt,
                KinematicsWorkspace& ws, Eigen::MatrixXd& J) {
  const int n = m.dof();
  q = m.clampToLimits(q);
  forwardKinematics(m, q, ws);
  Eigen::Matrix<double, 6, 1> e = poseError(target, flange ? ws.flange() : ws.tool);
  double cost = e.squaredNorm(), lambda = opt.lambda0;
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd g(n), qn(n);
  for (int it = 0; it < opt.maxIterations; ++it) {
    if (e.head<3>().norm() < opt.tolerance && e.tail<3>().norm() < opt.tolerance) break;
    geometricJacobian(m, ws, J, flange);
    H.noalias() = J.transpose() * J;
    g.noalias() = J.transpose() * e;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::MatrixXd Hd = H;
      Hd.diagonal().array() += lambda;
      qn = m.clampToLimits(q + Hd.ldlt().solve(g));
      forwardKinematics(m, qn, ws);
      const Eigen::Matrix<double, 6, 1> en = poseError(target, flange ? ws.flange() : ws.tool);
      if (en.squaredNorm() < cost) {
        improved = true;
        q = qn, e = en, cost = en.squaredNorm();
        lambda = std::max(lambda * 0.3, 1e-12);
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;  // stationary: closest reachable pose within the limits
  }
  forwardKinematics(m, q, ws);
  return {q, e.head<3>().norm(), e.tail<3>().norm()};
}

}  // namespace

IkResult solveDls(const model::RobotModel& m, const math::Transform& target, const Eigen::VectorXd& seed, bool flange,
                  const DlsOptions& opt) {
  KinematicsWorkspace ws(m);
  Eigen::MatrixXd J(6, m.dof());
  std::mt19937 rng(opt.randomSeed);
  auto converged = [&](const Attempt& a) { return a.pos < 1e-9 && a.rot < 1e-9; };
  Attempt best = descend(m, target, seed, flange, opt, ws, J);
  for (int r = 0; r < opt.restarts && !converged(best); ++r) {
    Eigen::VectorXd q0(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
      std::uniform_real_distribution<double> u(m.joints[i].limits.min, m.joints[i].limits.max);
      q0[i] = u(rng);
    }
    Attempt a = descend(m, target, q0, flange, opt, ws, J);
    if (std::max(a.pos, a.rot) < std::max(best.pos, best.rot)) best = a;
  }
  IkResult res;
  res.method = "dls";
  IkSolution s;
  s.q = best.q;
  s.positionError = best.pos;
  s.orientationError = best.rot;
  res.residual = std::max(best.pos, best.rot);
  res.reachable = converged(best);
  res.solutions.push_back(s);
  if (!res.reachable)
    res.message = "pose not reached within the joint limits: the closest misses it by " + missText(best.pos, best.rot);
  return res;
}

}  // namespace wb::kinematics
