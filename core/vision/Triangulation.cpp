// SPDX-License-Identifier: Apache-2.0
#include "vision/Triangulation.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace wb::vision {

std::optional<Midpoint> midpoint(const Ray& a, const Ray& b) {
  // Closest points a.o + s a.d and b.o + u b.d: the segment between them is normal to both.
  const Eigen::Vector3d w = a.origin - b.origin;
  const double A = a.dir.dot(a.dir), B = a.dir.dot(b.dir), C = b.dir.dot(b.dir);
  const double D = a.dir.dot(w), E = b.dir.dot(w);
  const double den = A * C - B * B;
  if (den < 1e-12 * A * C) return std::nullopt;
  const double s = (B * E - C * D) / den, u = (A * E - B * D) / den;
  const Eigen::Vector3d pa = a.origin + s * a.dir, pb = b.origin + u * b.dir;
  return Midpoint{0.5 * (pa + pb), (pa - pb).norm()};
}

namespace {
double reprojectionRms(const std::vector<Observation>& views, const Eigen::Vector3d& X) {
  double sum = 0;
  for (const auto& v : views) {
    Eigen::Vector2d px;
    if (!v.camera->project(X, px)) return INFINITY;
    sum += (px - v.pixel).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(views.size()));
}
}  // namespace

std::optional<Triangulation> triangulate(const std::vector<Observation>& views) {
  if (views.size() < 2) return std::nullopt;
  Triangulation out;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::vector<Ray> rays;
  rays.reserve(views.size());
  for (const auto& v : views) rays.push_back(v.camera->ray(v.pixel));
  for (std::size_t i = 0; i < rays.size(); ++i)
    for (std::size_t j = i + 1; j < rays.size(); ++j)
      if (auto m = midpoint(rays[i], rays[j])) {
        sum += m->point;
        out.largestGap = std::max(out.largestGap, m->gap);
        ++out.pairs;
      }
  if (out.pairs == 0) return std::nullopt;
  out.midpoint = sum / out.pairs;
  // DLT on normalised coordinates: x (r3 . X + t3) - (r1 . X + t1) = 0, and the same for y.
  Eigen::MatrixXd A(2 * views.size(), 4);
  for (std::size_t k = 0; k < views.size(); ++k) {
    const Camera& c = *views[k].camera;
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = c.R;
    P.col(3) = c.t;
    const Eigen::Vector2d n = c.normalised(views[k].pixel);
    A.row(static_cast<Eigen::Index>(2 * k)) = n.x() * P.row(2) - P.row(0);
    A.row(static_cast<Eigen::Index>(2 * k + 1)) = n.y() * P.row(2) - P.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  out.dlt = std::abs(X[3]) > 1e-12 ? Eigen::Vector3d(X.head<3>() / X[3]) : out.midpoint;
  out.midpointReprojection = reprojectionRms(views, out.midpoint);
  out.dltReprojection = reprojectionRms(views, out.dlt);
  return out;
}

}  // namespace wb::vision
