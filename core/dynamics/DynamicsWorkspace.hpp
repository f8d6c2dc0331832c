// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "kinematics/KinematicsWorkspace.hpp"

namespace wb::dynamics {

/// A wrench acting on the tool from outside, in the base frame: force [N] and moment [N m]
/// about the tool origin.
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

/// Everything the dynamics algorithms write, sized once for one model (no allocation later).
struct DynamicsWorkspace {
  explicit DynamicsWorkspace(const model::RobotModel& m)
      : kin(m), n(m.dof()), relR(n), relP(n), compMass(n), compH(n), compI(n), force(n), moment(n), D(n, n), rhs(n), tmp(n),
        llt(n), com(n), dD(n, Eigen::MatrixXd::Zero(n, n)), Jv(n, Eigen::MatrixXd::Zero(3, n)),
        Jw(n, Eigen::MatrixXd::Zero(3, n)), dJv(3, n), dJw(3, n), Iwl(n) {}

  kinematics::KinematicsWorkspace kin;
  int n;
  // Each joint's motion frame seen from its parent's (the world for joint 0): x_parent = R x + p.
  std::vector<Eigen::Matrix3d> relR;
  std::vector<Eigen::Vector3d> relP;
  // Composite bodies in local motion frames: mass, first moment m c, rotational inertia about the origin.
  std::vector<double> compMass;
  std::vector<Eigen::Vector3d> compH;
  std::vector<Eigen::Matrix3d> compI;
  // Newton-Euler: each link's inertial force and moment (about its frame origin), local frame.
  std::vector<Eigen::Vector3d> force, moment;
  Eigen::MatrixXd D;
  Eigen::VectorXd rhs, tmp;
  Eigen::LLT<Eigen::MatrixXd> llt;
  // Euler-Lagrange (base frame): centres of mass, dD/dq_k, centre-of-mass Jacobians, world inertias.
  std::vector<Eigen::Vector3d> com;
  std::vector<Eigen::MatrixXd> dD;
  std::vector<Eigen::MatrixXd> Jv, Jw;
  Eigen::MatrixXd dJv, dJw;
  std::vector<Eigen::Matrix3d> Iwl;
};

}  // namespace wb::dynamics
