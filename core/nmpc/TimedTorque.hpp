// SPDX-License-Identifier: Apache-2.0
#pragma once
// A torque controller wrapped to time every step; every `every`-th step's time is kept (in
// step with simulateTracking's recordEvery), with the NMPC's cost and evaluations when the
// controller is one. Capacity reserved up front; step() does not allocate.
#include <algorithm>
#include <chrono>
#include <vector>

#include "control/TorqueController.hpp"
#include "nmpc/Nmpc.hpp"

namespace wb::nmpc {

class TimedTorque final : public control::TorqueController {
 public:
  TimedTorque(control::TorqueController& inner, const Nmpc* nmpc, int every, std::size_t reserve)
      : inner_(inner), nmpc_(nmpc), every_(std::max(1, every)) {
    seconds.reserve(reserve);
    cost.reserve(nmpc ? reserve : 0);
  }
  const char* name() const noexcept override { return inner_.name(); }
  void reset() noexcept override {
    inner_.reset();
    k_ = 0;
  }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const control::JointReference& ref,
            Eigen::VectorXd& tau) noexcept override {
    const auto t0 = std::chrono::steady_clock::now();
    inner_.step(dt, q, qd, ref, tau);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (nmpc_) {
      evaluationsMax = std::max(evaluationsMax, nmpc_->last().evaluations);
      iterationsMax = std::max(iterationsMax, nmpc_->last().iterations);
      iterationsSum += nmpc_->last().iterations;
      ++steps;
    }
    if (k_++ % every_ == 0 && seconds.size() < seconds.capacity()) {
      seconds.push_back(s);
      if (nmpc_ && cost.size() < cost.capacity()) cost.push_back(nmpc_->last().cost);
    }
  }
  std::vector<double> seconds, cost;
  int evaluationsMax = 0;
  int iterationsMax = 0;
  long iterationsSum = 0, steps = 0;  ///< the NMPC's iterations over all steps, and the steps

 private:
  control::TorqueController& inner_;
  const Nmpc* nmpc_;
  int every_;
  long k_ = 0;
};

}  // namespace wb::nmpc
