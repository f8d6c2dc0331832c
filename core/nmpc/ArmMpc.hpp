// SPDX-License-Identifier: Apache-2.0
#pragma once
// The full-horizon MPC as a receding-horizon controller: each cycle, the reference over the
// horizon from now, the last solution shifted by the time that has passed (a cold start takes
// the reference's own inputs), DDP iterations until converged, the iteration limit or the
// deadline, and the first decision u_0 to apply. The planned states stay readable (the GUI
// draws the planned tool path). Preallocated; solve() does not allocate.
#include <functional>
#include <vector>

#include "nmpc/ArmMpcProblem.hpp"
#include "nmpc/Ddp.hpp"

namespace wb::nmpc {

/// DDP's settings for a cycle: a warm start needs few iterations.
inline DdpSettings mpcDdpSettings() {
  DdpSettings s;
  s.maxIterations = 4;
  s.improvementTolerance = 1e-9;
  return s;
}

class ArmMpc {
 public:
  ArmMpc(const model::RobotModel& m, const ArmMpcOptions& opt, std::vector<JointBox> boxes, std::vector<Sphere> spheres,
         DdpSettings s = mpcDdpSettings());

  /// Forget the last solution (a new run).
  void reset() noexcept { warm_ = false; }
  /// The first decision u for the measured (q, qd) at reference time t. `expired` (may be
  /// empty) is asked after each iteration. A non-finite solution is not applied: u is then the
  /// reference's own input and the next cycle starts cold.
  const DdpResult& solve(const trajectory::JointTrajectory& ref, double t, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& qd, Eigen::VectorXd& u, const std::function<bool()>& expired = {}) noexcept;
  const DdpResult& last() const { return last_; }
  ArmMpcProblem& problem() { return problem_; }
  const ArmMpcProblem& problem() const { return problem_; }
  /// Planned joints at t + k h, k = 0..N (k = 0: the measured state).
  auto plannedJoints(int k) const { return ddp_.state(k).head(n_); }
  int steps() const { return ddp_.steps(); }

 private:
  int n_;
  ArmMpcProblem problem_;
  Ddp ddp_;
  DdpResult last_;
  bool warm_ = false;
  double tPrev_ = 0;
  Eigen::VectorXd x0_, blend_;
};

}  // namespace wb::nmpc
