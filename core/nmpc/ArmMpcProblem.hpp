// SPDX-License-Identifier: Apache-2.0
#pragma once
// The full-horizon MPC of an arm as a DDP problem: state x = (q, q'), N decisions u_k, one per
// step of length h, each held over its step. Two kinds of decision:
//   ServoTarget - the maker's controller's joint target (the RV-2F): each axis answers as its
//                 servo, q'' = wn^2 (u - q) - 2 zeta wn q' (the robot file's `servo`);
//   Torque      - joint torques of a torque-driven arm, q'' = forward dynamics (q, q', u).
// A step is integrated in substeps of semi-implicit Euler (q' first, then q with the new q');
// its derivatives chain the substeps' exact Jacobians (constant for the servo, analytic
// rigid-body derivatives for torques), so the model DDP differentiates is the one it rolls out.
// Cost per step, each term a mean over the horizon (weights in ArmMpcWeights):
//   tracking   w_t |q - r|^2 + w_v |q' - r'|^2          r from the reference at t + k h
//   effort     w_u |S (u - u_r)|^2                     u_r: the input that makes the model follow
//              the reference exactly (servo: r + 2 zeta r'/wn + r''/wn^2; torque: inverse
//              dynamics), S: 1, or 1/kp for torques (kp of a PD+ loop at pdBandwidth), so both
//              kinds weigh the effort in rad
//   velocity   w_l sum max(0, |q'_i| - limit_i)^2      the file's velocity limits
//   obstacles  the NMPC's box term (compact or appendix D's) and sphere term, as in NmpcCost,
//              at every state and at every servo target (a configuration ahead of the arm),
//              times ArmMpcWeights' box and sphere factors
//   terminal   w_N times the tracking terms at x_N, and the obstacles there.
// Gauss-Newton Hessians: every non-quadratic term is a squared residual rho^2, differentiated
// as 2 rho grad(rho) and 2 grad(rho) grad(rho)^T. Preallocated; no allocation after setReference.
#include <memory>
#include <vector>

#include "dynamics/DynamicsDerivatives.hpp"
#include "nmpc/Ddp.hpp"
#include "nmpc/NmpcCost.hpp"
#include "nmpc/Penalty.hpp"
#include "nmpc/Sphere.hpp"
#include "trajectory/JointTrajectory.hpp"

namespace wb::nmpc {

enum class ArmControl { ServoTarget, Torque };

struct ArmMpcWeights {
  double tracking = 100.0;      ///< w_t [1/rad^2], as the NMPC's
  double velocity = 0.1;        ///< w_v [s^2/rad^2]
  /// w_u [1/rad^2] on servo targets: high, because the maker's controller (and the engine's
  /// safety filter) limit how fast a target may move; a lower weight plans target jumps the
  /// arm cannot be given, and the loop rings.
  double effort = 300.0;
  double torqueEffort = 0.01;    ///< w_u [1/rad^2] on torques (scaled by 1/kp: an exact model, no filter)
  double terminal = 10.0;       ///< w_N: the last state's tracking weight, times the running one
  double velocityLimit = 1e4;   ///< w_l [s^2/rad^2]
  double velocityLimitShare = 1.0;  ///< share of the file's velocity limit where the term starts
  /// Times the NMPC's box and sphere weights (chosen on the thesis's RV-2F run, README): the
  /// spheres' lower, so the arm passes them as closely as Levenberg-Marquardt does.
  double box = 30.0;
  double sphere = 9.0;
};

struct ArmMpcOptions {
  ArmControl control = ArmControl::ServoTarget;
  int steps = 20;       ///< N
  double step = 0.005;  ///< h [s]
  double maxSubstep = 0.001;  ///< s: a step is integrated in ceil(h / this) substeps
  ArmMpcWeights weights;
  CostWeights obstacles;  ///< the box and sphere terms (its tracking weights are not used)
  double linkRadius = 0.03;   ///< m
  double pdBandwidth = 10.0;  ///< rad/s: the torque effort's scale
  dynamics::DynamicsOptions dynamics;  ///< of the torque model
  int sphereCapacity = 0;
};

class ArmMpcProblem final : public DdpProblem {
 public:
  /// Throws std::invalid_argument naming a wrong size, step, weight, box or sphere.
  ArmMpcProblem(const model::RobotModel& m, const ArmMpcOptions& opt, std::vector<JointBox> boxes, std::vector<Sphere> spheres);

  int stateSize() const override { return 2 * n_; }
  int controlSize() const override { return n_; }
  int steps() const { return N_; }
  const ArmMpcOptions& options() const { return opt_; }

  /// The reference over the horizon from time t (r, r' and u_r at t + k h, k = 0..N).
  void setReference(const trajectory::JointTrajectory& ref, double t) noexcept;
  const Eigen::VectorXd& referenceInput(int k) const { return ur_[static_cast<std::size_t>(k)]; }
  const Eigen::VectorXd& referencePosition(int k) const { return r_[static_cast<std::size_t>(k)]; }

  void dynamics(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& next) noexcept override;
  void dynamicsDerivatives(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::MatrixXd& fx,
                           Eigen::MatrixXd& fu) noexcept override;
  double runningCost(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* lx, Eigen::VectorXd* lu,
                     Eigen::MatrixXd* lxx, Eigen::MatrixXd* luu, Eigen::MatrixXd* lux) noexcept override;
  double terminalCost(const Eigen::VectorXd& x, Eigen::VectorXd* lx, Eigen::MatrixXd* lxx) noexcept override;

  /// The obstacle part of the cost at configuration q (no weight 1/N).
  double obstacleCost(const Eigen::VectorXd& q) noexcept;
  /// Replace the spheres on line; as NmpcCost::setSpheres. No allocation.
  int setSpheres(const Sphere* spheres, int count) noexcept;
  int sphereCount() const { return activeSpheres_; }
  const std::vector<JointBox>& boxes() const { return boxes_; }

 private:
  /// A <- As A, B <- As B + Bs for one substep whose qdd derivatives are Aq_, Av_, Au_.
  void chainSubstep(Eigen::MatrixXd& A, Eigen::MatrixXd& B) noexcept;
  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u, Eigen::VectorXd& qdd) noexcept;
  /// Tracking and obstacle terms of state x with weight `scale`; gradient and GN Hessian into
  /// the state parts when lx is not null.
  double stateCost(const Eigen::VectorXd& x, int k, double scale, Eigen::VectorXd* lx, Eigen::MatrixXd* lxx) noexcept;
  double obstacleTerms(const Eigen::VectorXd& q, double scale, Eigen::VectorXd* lx, Eigen::MatrixXd* lxx) noexcept;
  void addResidual(double rho, const Eigen::VectorXd& grad, double scale, Eigen::VectorXd* lx, Eigen::MatrixXd* lxx) noexcept;

  const model::RobotModel& m_;
  ArmMpcOptions opt_;
  int n_, N_, sub_;
  double hs_;
  std::vector<JointBox> boxes_;
  std::vector<Sphere> spheres_;
  int activeSpheres_ = 0;
  ArmSegments arm_;
  dynamics::DerivativesWorkspace dws_;
  Eigen::VectorXd wn2_, damp_, effortScale_, vmax_;
  Eigen::VectorXd q_, qx_, qd_, qdd_, rdd_, grad_, clear_;
  Eigen::MatrixXd A_, B_, As_, Bs_, Aq_, Av_, Au_, tmpA_, tmpB_, servoA_, servoB_;
  std::vector<Eigen::VectorXd> r_, rd_, ur_;
};

}  // namespace wb::nmpc
