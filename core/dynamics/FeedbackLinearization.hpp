// SPDX-License-Identifier: Apache-2.0
#pragma once
// Input-output feedback linearisation for outputs y = h(q) - s(t): with the inverse-dynamics
// torque tau = D(q) qdd* + c + g, where J_h qdd* = v + s'' - Jdot_h qd, the output obeys y'' = v,
// and v = -Kd y' - Kp y makes every output channel a linear second-order system.
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

enum class OutputMap {
  Joints,        ///< h(q) = q (n outputs)
  ToolPosition,  ///< h(q) = tool position in the base frame (3 outputs; least squares if n != 3)
};

/// Jdot_h(q, qd) qd: the output acceleration at qdd = 0 (no gravity). Writes `out` (size of h).
void outputBiasAcceleration(const model::RobotModel& m, OutputMap h, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd, DynamicsWorkspace& ws,
                            Eigen::Ref<Eigen::VectorXd> out) noexcept;

/// h(q) and J_h(q).
void outputMap(const model::RobotModel& m, OutputMap h, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
               Eigen::Ref<Eigen::VectorXd> y, Eigen::Ref<Eigen::MatrixXd> J) noexcept;

/// Preallocated feedback-linearising controller (rigid model, no friction).
class FeedbackLinearization {
 public:
  FeedbackLinearization(const model::RobotModel& m, OutputMap h, double kp, double kd);
  int outputs() const { return static_cast<int>(y_.size()); }
  /// Torque for the reference s(t), s'(t), s''(t) (each the size of the output). No allocation.
  void torque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
              const Eigen::Ref<const Eigen::VectorXd>& s, const Eigen::Ref<const Eigen::VectorXd>& sd,
              const Eigen::Ref<const Eigen::VectorXd>& sdd, Eigen::Ref<Eigen::VectorXd> tau) noexcept;

 private:
  const model::RobotModel& m_;
  OutputMap h_;
  double kp_, kd_;
  DynamicsWorkspace ws_;
  Eigen::VectorXd y_, bias_, v_, qddStar_;
  Eigen::MatrixXd J_, JJt_;
  Eigen::LDLT<Eigen::MatrixXd> solver_;
};

}  // namespace wb::dynamics
