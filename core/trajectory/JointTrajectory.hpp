// SPDX-License-Identifier: Apache-2.0
#pragma once
// Joint-space approximations of a path through its knots (thesis ch. 3).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "trajectory/Knots.hpp"

namespace wb::trajectory {

enum class Method {
  Ptp3,      ///< cubic per segment, at rest at every knot (point to point)
  Ptp5,      ///< quintic per segment, at rest (zero velocity and acceleration) at every knot
  Spline3,   ///< C2 cubic spline through the knots, clamped: zero velocity at the first and last knot
  Spline5,   ///< quintic Hermite through the knots' q, qd = J^+ xdot, qdd = J^+ (xddot - Jdot qd): C2
  Bspline2,  ///< quadratic Bezier per segment, middle control point where the knot tangents meet (nearest point
             ///< of the carried-in tangent line when they do not): G1
};
const char* methodName(Method m);
[[nodiscard]] bool parseMethod(const std::string& s, Method& out);
const std::vector<Method>& allMethods();

class JointTrajectory {
 public:
  virtual ~JointTrajectory() = default;
  Method method() const { return method_; }
  double startTime() const { return t0_; }
  double endTime() const { return t1_; }
  int dof() const { return n_; }
  /// q, qd, qdd at time t (clamped to [start, end]).
  virtual void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                        Eigen::Ref<Eigen::VectorXd> qdd) const = 0;
  /// Knots (indices) where the method could not keep its continuity class (only C0 there).
  virtual std::vector<int> kinks() const { return {}; }

 protected:
  JointTrajectory(Method m, double t0, double t1, int n) : method_(m), t0_(t0), t1_(t1), n_(n) {}
  Method method_;
  double t0_, t1_;
  int n_;
};

/// Build `method` through the knots.
std::unique_ptr<JointTrajectory> approximate(Method method, const Knots& knots);

}  // namespace wb::trajectory
