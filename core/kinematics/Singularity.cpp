// SPDX-License-Identifier: Apache-2.0
#include "kinematics/Singularity.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace wb::kinematics {

SingularityReport analyseSingularity(const model::RobotModel& m, const Eigen::MatrixXd& J, double threshold) {
  SingularityReport r;
  // A positioning arm of 3 joints or fewer is judged on its translational rows alone: its
  // angular rows would mask, e.g., the stretched-out singularity of a planar two-link arm.
  const bool positionOnly = J.cols() <= 3;
  const Eigen::MatrixXd Jt = positionOnly ? Eigen::MatrixXd(J.topRows(3)) : J;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jt, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  r.fullRank = std::min<int>(static_cast<int>(Jt.rows()), static_cast<int>(J.cols()));
  r.sigmaMax = s.size() ? s[0] : 0.0;
  r.sigmaMin = r.fullRank > 0 ? s[r.fullRank - 1] : 0.0;
  r.manipulability = 1.0;
  for (int k = 0; k < r.fullRank; ++k) {
    r.manipulability *= s[k];
    if (s[k] > threshold) ++r.rank;
  }
  r.singular = r.rank < r.fullRank;
  // Null-space directions: V's columns for small singular values, and any beyond 6 rows.
  for (int k = 0; k < static_cast<int>(J.cols()); ++k) {
    const bool lost = k >= r.fullRank ? false : s[k] <= threshold;
    if (!lost) continue;
    std::vector<std::string> names;
    const Eigen::VectorXd v = svd.matrixV().col(k);
    for (int i = 0; i < v.size(); ++i)
      if (std::abs(v[i]) > 0.1) names.push_back(m.joints[i].name);
    r.lostDirections.push_back(names);
  }
  return r;
}

std::string SingularityReport::describe() const {
  std::ostringstream os;
  if (!singular) {
    os << "regular (rank " << rank << " of " << fullRank << ", sigma_min " << sigmaMin << ")";
    return os.str();
  }
  os << "singular: rank " << rank << " of " << fullRank << "; lost motion";
  for (std::size_t d = 0; d < lostDirections.size(); ++d) {
    os << (d ? "; " : " ") << "couples ";
    for (std::size_t i = 0; i < lostDirections[d].size(); ++i) os << (i ? "+" : "") << lostDirections[d][i];
  }
  return os.str();
}

Eigen::MatrixXd dampedPseudoInverse(const Eigen::MatrixXd& J, double epsilon, double lambdaMax) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double smin = s.size() ? s[s.size() - 1] : 0.0;
  const double l2 = smin >= epsilon ? 0.0 : (1.0 - (smin / epsilon) * (smin / epsilon)) * lambdaMax * lambdaMax;
  Eigen::VectorXd inv(s.size());
  for (int k = 0; k < s.size(); ++k) inv[k] = (s[k] * s[k] + l2) > 0 ? s[k] / (s[k] * s[k] + l2) : 0.0;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

}  // namespace wb::kinematics
