// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Penalty.hpp"

#include <cmath>

namespace wb::nmpc {

bool JointBox::contains(const Eigen::VectorXd& p) const { return distance(p) <= 0; }

double JointBox::distance(const Eigen::VectorXd& p) const { return ((p - centre).cwiseAbs() - halfSize).maxCoeff(); }

double penalty(const Eigen::VectorXd& p, const Eigen::VectorXd& start, const Eigen::VectorXd& end,
               const std::vector<JointBox>& obstacles, const PenaltyWeights& w) noexcept {
  double f = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double v = (start[i] - p[i]) * w.velocityScale;
    f += w.velocity * v * v * v * v;
    const double e = end[i] - p[i];
    f += w.endPoint * e * e;
  }
  for (const auto& o : obstacles) {
    double prod = 1;
    for (Eigen::Index j = 0; j < p.size(); ++j)
      prod *= std::atan(w.obstacleEdge * (p[j] - (o.centre[j] - o.halfSize[j]))) -
              std::atan(w.obstacleEdge * (p[j] - (o.centre[j] + o.halfSize[j])));
    f += w.obstacle * prod;
  }
  return f;
}

}  // namespace wb::nmpc
