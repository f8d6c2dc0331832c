// SPDX-License-Identifier: Apache-2.0
#include "control/PdNeural.hpp"

#include <cmath>
#include <random>

#include "control/Gains.hpp"

namespace wb::control {

PdNeural::PdNeural(int n, PdNeuralGains g) : g_(std::move(g)) {
  if (g_.lambda.size() != n || g_.kv.size() != n)
    throw GainError("PD+neural: lambda and kv need " + std::to_string(n) + " values");
  for (int i = 0; i < n; ++i) {
    if (!(g_.lambda[i] > 0)) throw GainError("PD+neural: joint " + std::to_string(i + 1) + ": lambda must be > 0");
    if (!(g_.kv[i] > 0)) throw GainError("PD+neural: joint " + std::to_string(i + 1) + ": kv must be > 0");
  }
  if (g_.hidden < 1) throw GainError("PD+neural: at least one hidden neuron");
  if (g_.learningRate.size() != n) throw GainError("PD+neural: the learning rate needs " + std::to_string(n) + " values");
  if (!(g_.learningRate.array() >= 0).all() || !(g_.kappa >= 0) || !(g_.robust >= 0) || !(g_.delta > 0))
    throw GainError("PD+neural: learning rates, kappa and robust gain must be >= 0, delta > 0");
  const int in = 5 * n + 1;
  std::mt19937 rng(g_.seed);
  std::normal_distribution<double> nd(0, 1.0 / std::sqrt(static_cast<double>(in)));
  V_.resize(in, g_.hidden);
  for (int i = 0; i < V_.size(); ++i) V_.data()[i] = nd(rng);
  W_ = Eigen::MatrixXd::Zero(g_.hidden, n);
  x_ = Eigen::VectorXd::Zero(in);
  h_ = Eigen::VectorXd::Zero(g_.hidden);
  e_ = ed_ = r_ = fr_ = Eigen::VectorXd::Zero(n);
}

void PdNeural::step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
                    Eigen::VectorXd& tau) noexcept {
  const Eigen::Index n = q.size();
  e_ = *ref.q - q;
  ed_ = *ref.qd - qd;
  r_ = ed_ + g_.lambda.cwiseProduct(e_);
  x_ << e_, ed_, *ref.q, *ref.qd, *ref.qdd, 1.0;
  h_.noalias() = V_.transpose() * x_;
  h_ = h_.array().tanh().matrix();
  tau.noalias() = W_.transpose() * h_;
  for (Eigen::Index i = 0; i < n; ++i) tau[i] += g_.kv[i] * r_[i] + g_.robust * std::tanh(r_[i] / g_.delta);
  // W += dt (h r^T - kappa |r| W) F, as a column scaling then a rank-one update (no temporaries).
  const double rn = r_.norm();
  for (Eigen::Index j = 0; j < n; ++j) W_.col(j) *= 1.0 - dt * g_.learningRate[j] * g_.kappa * rn;
  fr_ = g_.learningRate.cwiseProduct(r_);
  W_.noalias() += dt * h_ * fr_.transpose();
}

}  // namespace wb::control
