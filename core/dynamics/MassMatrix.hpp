#pragma once
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

/// Joint-space inertia D(q) of the rigid links by the composite-rigid-body algorithm
/// (spatial inertias about the base origin). Writes D (n x n, symmetric). No allocation.
void massMatrix(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                Eigen::Ref<Eigen::MatrixXd> D) noexcept;

/// The same, reusing the kinematics already in ws.kin (forwardKinematics called by the caller).
void massMatrixFromKinematics(const model::RobotModel& m, DynamicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> D) noexcept;

}  // namespace wb::dynamics
