#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "kinematics/KinematicsWorkspace.hpp"

namespace wb::dynamics {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// A wrench acting on the tool from outside, in the base frame: force [N] and moment [N m]
/// about the tool origin.
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

/// Everything the dynamics algorithms write, sized once for one model (no allocation later).
struct DynamicsWorkspace {
  explicit DynamicsWorkspace(const model::RobotModel& m)
      : kin(m), n(m.dof()), omega(n), alpha(n), accOrigin(n), com(n), inertiaWorld(n), force(n), moment(n),
        composite(n), D(n, n), rhs(n), tmp(n), llt(n), dD(n, Eigen::MatrixXd::Zero(n, n)), Jv(n, Eigen::MatrixXd::Zero(3, n)),
        Jw(n, Eigen::MatrixXd::Zero(3, n)), dJv(3, n), dJw(3, n), Iwl(n) {}

  kinematics::KinematicsWorkspace kin;
  int n;
  // Newton-Euler, base frame.
  std::vector<Eigen::Vector3d> omega, alpha, accOrigin, com;
  std::vector<Eigen::Matrix3d> inertiaWorld;
  std::vector<Eigen::Vector3d> force, moment;
  // Composite rigid bodies: spatial inertias about the base origin, (angular, linear) order.
  std::vector<Matrix6d> composite;
  Eigen::MatrixXd D;
  Eigen::VectorXd rhs, tmp;
  Eigen::LLT<Eigen::MatrixXd> llt;
  // Euler-Lagrange: dD/dq_k and the centre-of-mass Jacobians of each link.
  std::vector<Eigen::MatrixXd> dD;
  std::vector<Eigen::MatrixXd> Jv, Jw;
  Eigen::MatrixXd dJv, dJw;
  std::vector<Eigen::Matrix3d> Iwl;
};

}  // namespace wb::dynamics
