// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Ddp.hpp"

#include <algorithm>
#include <cmath>

namespace wb::nmpc {

namespace {
constexpr double kMuFloor = 1e-8;  // the smallest regularisation a failed step raises mu to
}

void Ddp::prepare(DdpProblem& p) {
  if (p.xp_.size() != nx_ || p.up_.size() != nu_) p.sizeScratch(nx_, nu_);
}

void DdpProblem::sizeScratch(int nx, int nu) {
  xp_.resize(nx), xm_.resize(nx), fp_.resize(nx), fm_.resize(nx);
  up_.resize(nu), um_.resize(nu);
}

void DdpProblem::dynamicsDerivatives(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::MatrixXd& fx,
                                     Eigen::MatrixXd& fu) noexcept {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp_ = x, xm_ = x;
    xp_[i] += fdStep, xm_[i] -= fdStep;
    dynamics(k, xp_, u, fp_);
    dynamics(k, xm_, u, fm_);
    fx.col(i) = (fp_ - fm_) / (2 * fdStep);
  }
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    up_ = u, um_ = u;
    up_[i] += fdStep, um_[i] -= fdStep;
    dynamics(k, x, up_, fp_);
    dynamics(k, x, um_, fm_);
    fu.col(i) = (fp_ - fm_) / (2 * fdStep);
  }
}

Ddp::Ddp(int nx, int nu, int N, DdpSettings s)
    : nx_(nx), nu_(nu), N_(N), s_(s), xs_(N + 1, Eigen::VectorXd::Zero(nx)), us_(N, Eigen::VectorXd::Zero(nu)),
      xt_(N + 1, Eigen::VectorXd::Zero(nx)), ut_(N, Eigen::VectorXd::Zero(nu)), kff_(N, Eigen::VectorXd::Zero(nu)),
      K_(N, Eigen::MatrixXd::Zero(nu, nx)), lxk_(N, Eigen::VectorXd::Zero(nx)), luk_(N, Eigen::VectorXd::Zero(nu)),
      fxk_(N, Eigen::MatrixXd::Zero(nx, nx)), fuk_(N, Eigen::MatrixXd::Zero(nx, nu)), lxxk_(N, Eigen::MatrixXd::Zero(nx, nx)),
      luuk_(N, Eigen::MatrixXd::Zero(nu, nu)), luxk_(N, Eigen::MatrixXd::Zero(nu, nx)), lxN_(nx), ushift_(nu),
      lxxN_(nx, nx), Vx_(nx), Qx_(nx), Qu_(nu), Vxx_(nx, nx), Qxx_(nx, nx), Quu_(nu, nu), Qux_(nu, nx), VxxFx_(nx, nx),
      VxxFu_(nx, nu), QuuK_(nu, nx), Quk_(nu), dx_(nx), llt_(nu) {}

void Ddp::setControls(const std::vector<Eigen::VectorXd>& us) {
  for (int k = 0; k < N_ && k < static_cast<int>(us.size()); ++k) us_[static_cast<std::size_t>(k)] = us[static_cast<std::size_t>(k)];
}

void Ddp::shift() noexcept {
  for (int k = 0; k + 1 < N_; ++k) us_[static_cast<std::size_t>(k)] = us_[static_cast<std::size_t>(k + 1)];
}

void Ddp::shiftBy(double steps) noexcept {
  if (!(steps > 0) || N_ == 0) return;
  for (int k = 0; k < N_; ++k) {  // reads only indices >= k: in place, front to back
    const double at = std::min(k + steps, static_cast<double>(N_ - 1));
    const int i0 = static_cast<int>(std::floor(at));
    const int i1 = std::min(i0 + 1, N_ - 1);
    const double f = at - i0;
    ushift_ = (1 - f) * us_[static_cast<std::size_t>(i0)] + f * us_[static_cast<std::size_t>(i1)];
    us_[static_cast<std::size_t>(k)] = ushift_;
  }
}

double Ddp::rollout(DdpProblem& p, const Eigen::VectorXd& x0) noexcept {
  xs_[0] = x0;
  double J = 0;
  for (int k = 0; k < N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    J += p.runningCost(k, xs_[i], us_[i], nullptr, nullptr, nullptr, nullptr, nullptr);
    p.dynamics(k, xs_[i], us_[i], xs_[i + 1]);
  }
  return J + p.terminalCost(xs_[static_cast<std::size_t>(N_)], nullptr, nullptr);
}

void Ddp::linearize(DdpProblem& p) noexcept {
  p.terminalCost(xs_[static_cast<std::size_t>(N_)], &lxN_, &lxxN_);
  for (int k = 0; k < N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    p.runningCost(k, xs_[i], us_[i], &lxk_[i], &luk_[i], &lxxk_[i], &luuk_[i], &luxk_[i]);
    p.dynamicsDerivatives(k, xs_[i], us_[i], fxk_[i], fuk_[i]);
  }
}

bool Ddp::backward(double mu) noexcept {
  expected_ = 0;
  Vx_ = lxN_;
  Vxx_ = lxxN_;
  for (int k = N_ - 1; k >= 0; --k) {
    const auto i = static_cast<std::size_t>(k);
    const Eigen::MatrixXd &fx = fxk_[i], &fu = fuk_[i];
    // Q = l + V(f): Gauss-Newton (the dynamics' second derivatives are left out).
    Qx_.noalias() = lxk_[i] + fx.transpose() * Vx_;
    Qu_.noalias() = luk_[i] + fu.transpose() * Vx_;
    VxxFx_.noalias() = Vxx_ * fx;
    VxxFu_.noalias() = Vxx_ * fu;
    Qxx_.noalias() = lxxk_[i] + fx.transpose() * VxxFx_;
    Quu_.noalias() = luuk_[i] + fu.transpose() * VxxFu_;
    Qux_.noalias() = luxk_[i] + fu.transpose() * VxxFx_;
    Quu_.diagonal().array() += mu;
    llt_.compute(Quu_);
    if (llt_.info() != Eigen::Success) return false;
    kff_[i] = -Qu_;
    llt_.solveInPlace(kff_[i]);
    K_[i] = -Qux_;
    llt_.solveInPlace(K_[i]);
    // V = Q + K' Quu K + K' Qu + Qux' K ... in the symmetric form of the regularised solve.
    Quk_.noalias() = Quu_ * kff_[i];
    expected_ += kff_[i].dot(Qu_) + 0.5 * kff_[i].dot(Quk_);  // the model's change of cost at alpha = 1
    Quk_ += Qu_;
    Vx_ = Qx_;
    Vx_.noalias() += K_[i].transpose() * Quk_;
    Vx_.noalias() += Qux_.transpose() * kff_[i];
    Vxx_ = Qxx_;
    QuuK_.noalias() = Quu_ * K_[i];
    Vxx_.noalias() += K_[i].transpose() * QuuK_;
    Vxx_.noalias() += K_[i].transpose() * Qux_;
    Vxx_.noalias() += Qux_.transpose() * K_[i];
    for (Eigen::Index r = 0; r < nx_; ++r)  // symmetric again (round-off), in place
      for (Eigen::Index c = r + 1; c < nx_; ++c) Vxx_(r, c) = Vxx_(c, r) = 0.5 * (Vxx_(r, c) + Vxx_(c, r));
  }
  return true;
}

double Ddp::forward(DdpProblem& p, double alpha) noexcept {
  xt_[0] = xs_[0];
  double J = 0;
  for (int k = 0; k < N_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ut_[i] = us_[i] + alpha * kff_[i];
    dx_ = xt_[i] - xs_[i];
    ut_[i].noalias() += K_[i] * dx_;
    J += p.runningCost(k, xt_[i], ut_[i], nullptr, nullptr, nullptr, nullptr, nullptr);
    p.dynamics(k, xt_[i], ut_[i], xt_[i + 1]);
  }
  return J + p.terminalCost(xt_[static_cast<std::size_t>(N_)], nullptr, nullptr);
}

DdpResult Ddp::solve(DdpProblem& p, const Eigen::VectorXd& x0, const std::function<bool()>& expired) noexcept {
  DdpResult r;
  if (x0.size() != nx_ || p.stateSize() != nx_ || p.controlSize() != nu_) return r;  // not this solver's problem
  if (p.xp_.size() != nx_ || p.up_.size() != nu_) p.sizeScratch(nx_, nu_);  // the first solve of a problem (prepare())
  r.cost = rollout(p, x0);
  r.rollouts = 1;
  double mu = s_.regularisation;
  bool linearized = false;  // the derivatives belong to the current trajectory
  for (; r.iterations < s_.maxIterations; ++r.iterations) {
    if (r.iterations > 0 && expired && expired()) {
      r.stoppedByDeadline = true;
      break;
    }
    if (!linearized) linearize(p);
    linearized = true;
    while (!backward(mu)) {  // Q_uu not positive: regularise more
      mu = std::max(10 * mu, kMuFloor);
      if (mu > s_.regularisationMax || (r.iterations > 0 && expired && expired())) return r;
    }
    // The model sees no decrease worth a step: a minimum (the Gauss-Newton model's), judged
    // only at the base regularisation (a large mu shrinks every predicted step).
    if (mu <= std::max(s_.regularisation, kMuFloor) &&
        -expected_ <= s_.improvementTolerance * std::max(1.0, std::abs(r.cost))) {
      r.converged = true;
      break;
    }
    double alpha = 1;
    bool accepted = false;
    for (int ls = 0; ls < s_.lineSearchSteps; ++ls, alpha *= 0.5) {
      const double J = forward(p, alpha);
      ++r.rollouts;
      if (std::isfinite(J) && J < r.cost) {
        std::swap(xs_, xt_);
        std::swap(us_, ut_);
        r.lastStep = alpha;
        r.cost = J;
        accepted = true;
        linearized = false;
        break;
      }
    }
    if (accepted) {
      mu = std::max(s_.regularisation, mu / 10);
    } else {  // the model is poor here: trust it less
      r.lastStep = 0;
      mu = std::max(10 * mu, kMuFloor);
      if (mu > s_.regularisationMax) break;
    }
  }
  return r;
}

}  // namespace wb::nmpc
