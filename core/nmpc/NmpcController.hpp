// SPDX-License-Identifier: Apache-2.0
#pragma once
// The NMPC as an engine controller on a position-commanded arm (the RV-2F's real-time link):
// every cycle one Nmpc step from the measured joints; its decision p is the joint target
// commanded. Live, the time budget is a share of the engine period, so the cycle never
// overruns because of the optimiser (anytime: the best point so far is applied). With a feed,
// the cameras' latest spheres replace the cost's spheres at the start of each step.
#include <memory>

#include "engine/Controller.hpp"
#include "nmpc/Nmpc.hpp"
#include "nmpc/ObstacleFeed.hpp"

namespace wb::nmpc {

struct NmpcControllerOptions {
  NmpcOptions nmpc;
  double settle = 0.3;        ///< s after the reference ends before the task finishes
  /// Budget = this share of the period when nmpc.budget is 0; 0 keeps the step unbounded
  /// (virtual-time experiments, deterministic).
  double budgetShare = 0.15;
  /// Spheres from the cameras, taken each step (the cost gets room for ObstacleSet::kMax).
  std::shared_ptr<ObstacleFeed> feed;
};

class NmpcController final : public engine::Controller {
 public:
  NmpcController(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
                 std::vector<JointBox> boxes, std::vector<Sphere> spheres, NmpcControllerOptions opt);
  const char* name() const noexcept override;
  void start(const engine::ControlInput& in) noexcept override;
  engine::ControlStatus step(const engine::ControlInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept override;

  Nmpc& nmpc() { return nmpc_; }
  const NmpcStep& last() const { return nmpc_.last(); }

 private:
  NmpcControllerOptions opt_;
  Nmpc nmpc_;
  double t0_ = 0;
  Eigen::VectorXd qd_, qdd_;
  ObstacleSet set_;
  std::array<Sphere, ObstacleSet::kMax> fed_;
};

}  // namespace wb::nmpc
