// SPDX-License-Identifier: Apache-2.0
#pragma once
// The NMPC on a torque-driven arm (the two-link mechanism and the Stanford arm of the
// thesis's horizon comparison): the decision p is the set-point of an inner PD+ loop,
// tau = Kp (p - q) - Kd q' + g(q), the same loop the predictor integrates. A
// TorqueController, so it runs in simulateTracking beside the other controllers.
#include <memory>

#include "control/TorqueController.hpp"
#include "nmpc/Nmpc.hpp"

namespace wb::nmpc {

class NmpcTorque final : public control::TorqueController {
 public:
  /// opt.plant is set to PdPlus, and the terminal velocity term off: the decision is a strong
  /// input here and the horizon's error alone tracks best (measured: 20x lower error).
  NmpcTorque(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
             std::vector<JointBox> boxes, std::vector<Sphere> spheres, NmpcOptions opt);
  const char* name() const noexcept override;
  void reset() noexcept override;
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const control::JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;
  Nmpc& nmpc() { return nmpc_; }

 private:
  static NmpcOptions withPdPlus(NmpcOptions o) {
    o.plant = PlantModel::PdPlus;
    o.weights.terminalVelocity = 0;
    return o;
  }
  Nmpc nmpc_;
  double t_ = 0;
  Eigen::VectorXd p_;
};

}  // namespace wb::nmpc
