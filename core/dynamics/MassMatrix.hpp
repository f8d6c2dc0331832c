// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

/// Joint-space inertia D(q) of the rigid links by the composite-rigid-body algorithm, in local
/// motion frames. Writes D (n x n, symmetric). No allocation.
void massMatrix(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                Eigen::Ref<Eigen::MatrixXd> D) noexcept;

/// The same, reusing ws.relR / ws.relP already computed for this q (relativeTransforms).
void massMatrixFromRelative(const model::RobotModel& m, DynamicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> D) noexcept;

}  // namespace wb::dynamics
