// SPDX-License-Identifier: Apache-2.0
#pragma once
// PD plus a neural network that learns the arm's nonlinear part online (after Lewis, Jagannathan
// and Yesildirek), with a robustifying term:
//   e = q_ref - q, r = e' + Lambda e,  x = [e; e'; q_ref; qd_ref; qdd_ref; 1]
//   tau = Kv r + W^T tanh(V^T x) + kr tanh(r / delta)
//   W' = (h r^T - kappa |r| W) F      (h = tanh(V^T x); V fixed, random, seeded; F diagonal per joint)
// The e-modification (kappa) keeps W bounded without persistent excitation.
#include <cstdint>

#include "control/TorqueController.hpp"

namespace wb::control {

struct PdNeuralGains {
  Eigen::VectorXd lambda;        ///< 1/s, > 0
  Eigen::VectorXd kv;            ///< N m s/rad, > 0 (PD part: Kv r = Kv e' + Kv Lambda e)
  int hidden = 20;               ///< neurons
  Eigen::VectorXd learningRate;  ///< F per joint (scale it with the joint's inertia), >= 0
  double kappa = 0.01;           ///< e-modification
  double robust = 0;             ///< kr [N m]
  double delta = 0.01;           ///< width of the smooth sign [rad/s]
  std::uint32_t seed = 1;        ///< input weights V
};

class PdNeural final : public TorqueController {
 public:
  /// Throws GainError on bad gains.
  PdNeural(int dof, PdNeuralGains g);
  const char* name() const noexcept override { return "pd+neural"; }
  void reset() noexcept override { W_.setZero(); }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;
  const Eigen::MatrixXd& outputWeights() const { return W_; }

 private:
  PdNeuralGains g_;
  Eigen::MatrixXd V_, W_;  // (5n+1) x h, h x n
  Eigen::VectorXd x_, h_, e_, ed_, r_, fr_;
};

}  // namespace wb::control
