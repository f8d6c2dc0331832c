// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/RobotModel.hpp"

namespace wb::kinematics {

struct SingularityReport {
  int rank = 0;         ///< numerical rank of J
  int fullRank = 0;     ///< min(rows analysed, dof): 6 rows, or the 3 translational ones for dof <= 3
  double sigmaMin = 0;  ///< smallest of the fullRank singular values
  double sigmaMax = 0;
  double manipulability = 0;  ///< product of the fullRank singular values (= sqrt(det(J J^T)) for dof >= 6)
  bool singular = false;      ///< rank < fullRank
  /// Joints taking part in each lost direction (the right-singular vector of each
  /// singular value below the threshold; components above 0.1 in magnitude).
  std::vector<std::vector<std::string>> lostDirections;
  std::string describe() const;
};

/// SVD-based report on a 6 x dof Jacobian (its translational rows only when dof <= 3).
/// `threshold`: singular values below it count as lost.
SingularityReport analyseSingularity(const model::RobotModel& m, const Eigen::MatrixXd& J, double threshold = 1e-6);

/// Damped pseudo-inverse J+ = V diag(s / (s^2 + l^2)) U^T, which equals J^T (J J^T)^-1 when J has
/// full row rank and damping is 0. Damping grows smoothly as sigma_min falls below `epsilon`
/// (l^2 = (1 - (s_min/epsilon)^2) * lambdaMax^2), so the inverse stays bounded at singularities.
Eigen::MatrixXd dampedPseudoInverse(const Eigen::MatrixXd& J, double epsilon = 1e-3, double lambdaMax = 1e-2);

}  // namespace wb::kinematics
