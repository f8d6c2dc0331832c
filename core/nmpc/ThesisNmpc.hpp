#pragma once
// NMPC in the thesis's mode, as it ran on the RV-2F over the real-time link: every cycle,
// Powell's method (appendix D settings) chooses the joint target p that minimises the
// appendix-D penalty with start = the measured joints and end = the reference a look-ahead
// ahead; p is commanded. Anytime: a time budget per step stops Powell with the best point.
#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "engine/Controller.hpp"
#include "nmpc/Penalty.hpp"
#include "nmpc/Powell.hpp"
#include "trajectory/JointTrajectory.hpp"

namespace wb::nmpc {

struct ThesisNmpcOptions {
  PowellSettings powell;
  PenaltyWeights weights;
  double lookahead = 0.0;    ///< s ahead on the reference for `end`
  double settle = 0.3;       ///< s after the reference ends before the task finishes
  double budget = 0.0;       ///< s of wall time per step (0: no limit, deterministic)
};

class ThesisNmpc final : public engine::Controller {
 public:
  ThesisNmpc(std::shared_ptr<const trajectory::JointTrajectory> reference, std::vector<JointBox> obstacles,
             ThesisNmpcOptions opt = {});
  const char* name() const noexcept override { return "nmpc-powell"; }
  void start(const engine::ControlInput& in) noexcept override;
  engine::ControlStatus step(const engine::ControlInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept override;

  const std::vector<JointBox>& obstacles() const { return obstacles_; }
  /// Of the last step: Powell's evaluations and whether the budget cut it short.
  const PowellResult& lastResult() const { return last_; }

 private:
  class Cost final : public Objective {
   public:
    const Eigen::VectorXd* start = nullptr;
    const Eigen::VectorXd* end = nullptr;
    const std::vector<JointBox>* obstacles = nullptr;
    const PenaltyWeights* weights = nullptr;
    double operator()(const Eigen::VectorXd& p) noexcept override { return penalty(p, *start, *end, *obstacles, *weights); }
  };

  std::shared_ptr<const trajectory::JointTrajectory> ref_;
  std::vector<JointBox> obstacles_;
  ThesisNmpcOptions opt_;
  Powell powell_;
  Cost cost_;
  PowellResult last_;
  double t0_ = 0;
  std::chrono::steady_clock::time_point deadline_;
  std::function<bool()> expired_;
  Eigen::VectorXd start_, end_, x_, qd_, qdd_;
};

}  // namespace wb::nmpc
