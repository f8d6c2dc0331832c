// SPDX-License-Identifier: Apache-2.0
#pragma once
// Differential dynamic programming for a full-horizon MPC: N decisions u_0 .. u_{N-1} of a
// discrete-time system x_{k+1} = f_k(x_k, u_k), cost sum_k l_k(x_k, u_k) + l_N(x_N). Each
// iteration is iLQR: a backward pass on the Gauss-Newton (first-order dynamics) model of the
// cost-to-go with a Levenberg regularisation mu on Q_uu, then a forward pass on the true
// dynamics with the feedback gains and a backtracking line search on the feed-forward step
// (alpha = 1, 1/2, ... accepted on the actual cost's decrease). The derivatives are taken once
// per iteration, so a retry at a larger mu costs only the backward pass. Warm-started by
// shifting the last solution by the time that has passed. Anytime: a deadline checked after
// each iteration (the first always runs) keeps the best trajectory so far. Preallocated: an
// iteration does not allocate.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace wb::nmpc {

/// What DDP minimises. Derivatives are asked at (x, u) along the current trajectory; the
/// defaults of dynamicsDerivatives are central differences of dynamics().
class DdpProblem {
 public:
  virtual ~DdpProblem() = default;
  virtual int stateSize() const = 0;
  virtual int controlSize() const = 0;
  virtual void dynamics(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& next) noexcept = 0;
  /// fx = d f / d x, fu = d f / d u. Default: central differences with step `fdStep`.
  virtual void dynamicsDerivatives(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::MatrixXd& fx,
                                   Eigen::MatrixXd& fu) noexcept;
  /// The running cost l_k(x, u); with the derivatives when `lx` is not null (Gauss-Newton
  /// Hessians: lxx, luu, lux).
  virtual double runningCost(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* lx,
                             Eigen::VectorXd* lu, Eigen::MatrixXd* lxx, Eigen::MatrixXd* luu, Eigen::MatrixXd* lux) noexcept = 0;
  virtual double terminalCost(const Eigen::VectorXd& x, Eigen::VectorXd* lx, Eigen::MatrixXd* lxx) noexcept = 0;

  double fdStep = 1e-6;

 protected:
  /// Room for the default derivatives (sized by Ddp::prepare, or by the first solve).
  void sizeScratch(int nx, int nu);

 private:
  friend class Ddp;
  Eigen::VectorXd xp_, xm_, up_, um_, fp_, fm_;
};

struct DdpSettings {
  int maxIterations = 10;
  double regularisation = 1e-6;  ///< mu, added to Q_uu's diagonal (raised when Q_uu is not positive)
  double regularisationMax = 1e6;
  int lineSearchSteps = 8;        ///< alpha = 1, 1/2, ..., 1/2^(steps-1)
  double improvementTolerance = 1e-12;  ///< stop when the model predicts a smaller decrease (relative)
};

struct DdpResult {
  double cost = 0;
  int iterations = 0;
  int rollouts = 0;  ///< trajectories simulated (the first, and each line-search trial)
  bool converged = false;
  bool stoppedByDeadline = false;
  double lastStep = 0;  ///< the accepted alpha of the last iteration (0: none accepted)
};

class Ddp {
 public:
  /// N steps, decisions of size nu on states of size nx.
  Ddp(int nx, int nu, int N, DdpSettings s = {});
  int steps() const { return N_; }

  /// Size `p`'s scratch for this solver, outside the cycle (solve() does it on first use).
  void prepare(DdpProblem& p);
  /// Minimise from x0, starting from the current controls (zeros, a warm start or a shift).
  /// At least one iteration runs; `expired` is asked after each. A problem of other sizes is
  /// not solved (cost 0, no iteration).
  DdpResult solve(DdpProblem& p, const Eigen::VectorXd& x0, const std::function<bool()>& expired = {}) noexcept;
  /// Move every control one step earlier (the last one kept): the warm start of the next cycle.
  void shift() noexcept;
  /// Move the controls `steps` (>= 0, any fraction) steps earlier, linearly interpolated
  /// between neighbours; the last one is held. For a cycle shorter than a step.
  void shiftBy(double steps) noexcept;
  void setControls(const std::vector<Eigen::VectorXd>& us);
  void setControl(int k, const Eigen::VectorXd& u) noexcept { us_[static_cast<std::size_t>(k)] = u; }
  const Eigen::VectorXd& control(int k) const { return us_[static_cast<std::size_t>(k)]; }
  const Eigen::VectorXd& state(int k) const { return xs_[static_cast<std::size_t>(k)]; }
  const Eigen::MatrixXd& gain(int k) const { return K_[static_cast<std::size_t>(k)]; }

 private:
  double rollout(DdpProblem& p, const Eigen::VectorXd& x0) noexcept;
  void linearize(DdpProblem& p) noexcept;
  bool backward(double mu) noexcept;
  double forward(DdpProblem& p, double alpha) noexcept;

  int nx_, nu_, N_;
  DdpSettings s_;
  std::vector<Eigen::VectorXd> xs_, us_, xt_, ut_, kff_;
  std::vector<Eigen::MatrixXd> K_;
  // The derivatives along the current trajectory, per step (and lxN_, lxxN_ at its end).
  std::vector<Eigen::VectorXd> lxk_, luk_;
  std::vector<Eigen::MatrixXd> fxk_, fuk_, lxxk_, luuk_, luxk_;
  Eigen::VectorXd lxN_, ushift_;
  Eigen::MatrixXd lxxN_;
  Eigen::VectorXd Vx_, Qx_, Qu_;
  Eigen::MatrixXd Vxx_, Qxx_, Quu_, Qux_, VxxFx_, VxxFu_, QuuK_;
  Eigen::VectorXd Quk_, dx_;
  double expected_ = 0;  ///< the backward pass's predicted change of cost for the full step
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace wb::nmpc
