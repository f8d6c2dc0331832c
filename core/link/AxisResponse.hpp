// SPDX-License-Identifier: Apache-2.0
#pragma once
// An axis of the simulated controller that answers as an identified model instead of its
// servo and the rigid body: at the link period, y(k) = y0 + (num / den)(u - u0), u the
// joint target, y the joint. Fixed capacity (orders up to 15), so the cycle allocates nothing.
#include <array>
#include <string>

namespace wb::link {

struct AxisResponse {
  static constexpr int kMax = 16;
  int axis = 0;  ///< 0-based joint index
  std::array<double, kMax> num{}, den{};
  int nNum = 0, nDen = 0;  ///< coefficients used (den[0] != 0)
  double u0 = 0, y0 = 0;   ///< operating point
  double dt = 0;           ///< s, the sample time the model was identified at
  std::string source;      ///< where it came from, for messages ("model.json")
};

/// The response running in the emulator: the filter's past inputs and outputs.
class AxisFilter {
 public:
  void configure(const AxisResponse& r) noexcept {
    r_ = r;
    u_.fill(0);
    y_.fill(0);
  }
  /// Steady state at position q (the target equal to it).
  void reset(double q) noexcept {
    u_.fill(q - r_.u0);
    y_.fill(q - r_.y0);
  }
  /// One period with target u; returns the new position.
  double step(double u) noexcept {
    for (int k = AxisResponse::kMax - 1; k > 0; --k) u_[static_cast<std::size_t>(k)] = u_[static_cast<std::size_t>(k - 1)];
    u_[0] = u - r_.u0;
    double s = 0;
    for (int k = 0; k < r_.nNum; ++k) s += r_.num[static_cast<std::size_t>(k)] * u_[static_cast<std::size_t>(k)];
    for (int k = 1; k < r_.nDen; ++k) s -= r_.den[static_cast<std::size_t>(k)] * y_[static_cast<std::size_t>(k - 1)];
    const double y = s / r_.den[0];
    for (int k = AxisResponse::kMax - 1; k > 0; --k) y_[static_cast<std::size_t>(k)] = y_[static_cast<std::size_t>(k - 1)];
    y_[0] = y;
    return r_.y0 + y;
  }
  const AxisResponse& response() const { return r_; }

 private:
  AxisResponse r_;
  std::array<double, AxisResponse::kMax> u_{}, y_{};
};

}  // namespace wb::link
