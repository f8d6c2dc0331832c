// SPDX-License-Identifier: Apache-2.0
#pragma once
// The NMPC as an engine controller on a position-commanded arm (the RV-2F's real-time link):
// every cycle one Nmpc step from the measured joints; its decision p is the joint target
// commanded. Live, the time budget is a share of the engine period, so the cycle never
// overruns because of the optimiser (anytime: the best point so far is applied). With a feed,
// the cameras' latest spheres replace the cost's spheres at the start of each step.
#include <memory>

#include "engine/MotionGenerator.hpp"
#include "kinematics/KinematicsWorkspace.hpp"
#include "nmpc/Nmpc.hpp"
#include "nmpc/PlannedPath.hpp"
#include "world/ObstacleFeed.hpp"

namespace wb::nmpc {

struct NmpcMotionOptions {
  NmpcOptions nmpc;
  double settle = 0.3;  ///< s after the reference ends before the motion may finish
  /// > 0: after `settle`, go on until every joint is this close to the reference's end [rad or
  /// m], at most until maxSettle after the end (an anytime solver may lag when the machine is
  /// busy). 0: finish at `settle`.
  double arrival = 0;
  double maxSettle = 2.0;  ///< s
  /// Budget = this share of the period when nmpc.budget is 0; 0 keeps the step unbounded
  /// (virtual-time experiments, deterministic).
  double budgetShare = 0.15;
  /// Spheres from the cameras, taken each step (the cost gets room for world::ObstacleSet::kMax).
  std::shared_ptr<world::ObstacleFeed> feed;
  /// With the full-horizon MPC: its planned tool path, published every step (may be null).
  std::shared_ptr<PlannedPathFeed> plan;
};

class NmpcMotion final : public engine::MotionGenerator {
 public:
  NmpcMotion(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
             std::vector<JointBox> boxes, std::vector<Sphere> spheres, const NmpcMotionOptions& opt);
  const char* name() const noexcept override;
  void start(const engine::MotionInput& in) noexcept override;
  engine::MotionStatus step(const engine::MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept override;

  Nmpc& nmpc() { return nmpc_; }
  const NmpcStep& last() const { return nmpc_.last(); }

 private:
  void publishPlan() noexcept;

  NmpcMotionOptions opt_;
  Nmpc nmpc_;
  double t0_ = 0;
  Eigen::VectorXd qd_, qdd_;
  world::ObstacleSet set_;
  kinematics::KinematicsWorkspace kin_;
  PlannedPath path_;
  Eigen::VectorXd qPlan_;
  std::shared_ptr<const model::RobotModel> m_;
  std::array<Sphere, world::ObstacleSet::kMax> fed_;
};

}  // namespace wb::nmpc
