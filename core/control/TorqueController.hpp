// SPDX-License-Identifier: Apache-2.0
#pragma once
// A joint-torque tracking controller: reads the measured state and the reference, writes the
// torques for the next step. Constructed (and its gains checked) outside the loop; step()
// never allocates or throws.
#include <Eigen/Core>

namespace wb::control {

struct JointReference {
  const Eigen::VectorXd* q = nullptr;    ///< rad (m)
  const Eigen::VectorXd* qd = nullptr;   ///< rad/s
  const Eigen::VectorXd* qdd = nullptr;  ///< rad/s^2
};

class TorqueController {
 public:
  virtual ~TorqueController() = default;
  virtual const char* name() const noexcept = 0;
  /// Forget integrator and adaptation state (a new run).
  virtual void reset() noexcept {}
  virtual void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
                    Eigen::VectorXd& tau) noexcept = 0;
};

}  // namespace wb::control
