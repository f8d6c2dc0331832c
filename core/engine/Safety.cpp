// SPDX-License-Identifier: Apache-2.0
#include "engine/Safety.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/Status.hpp"

namespace wb::engine {

SafetyLimits SafetyLimits::fromModel(const model::RobotModel& m, double margin, double defaultVelocity,
                                     double defaultAcceleration) {
  const int n = m.dof();
  SafetyLimits s;
  s.hardMin.resize(n);
  s.hardMax.resize(n);
  s.softMin.resize(n);
  s.softMax.resize(n);
  s.velocity.resize(n);
  s.acceleration.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto& l = m.joints[static_cast<std::size_t>(i)].limits;
    s.hardMin[i] = l.min;
    s.hardMax[i] = l.max;
    const double pad = margin * (l.max - l.min);
    s.softMin[i] = l.min + pad;
    s.softMax[i] = l.max - pad;
    s.velocity[i] = l.velocity > 0 ? l.velocity : defaultVelocity;
    s.acceleration[i] = l.acceleration > 0 ? l.acceleration : defaultAcceleration;
  }
  return s;
}

namespace {
// The largest step d from which the steps d, d - a, d - 2a, ... (while positive) add up to
// at most `room`. With m such steps the sum is m d - a m (m - 1) / 2, linear in d on
// ((m - 1) a, m a]. The answer lies just below sqrt(2 a room), so the search starts a
// little under that m and walks up (for smaller m the solution lies above m a).
double maxStepTowards(double room, double a) noexcept {
  if (!(room > 0)) return 0;
  if (!(a > 0)) return room;
  const double estimate = std::sqrt(2 * a * room);
  for (int m = std::max(1, static_cast<int>(estimate / a) - 2); m < 1000000; ++m) {
    const double d = (room + a * m * (m - 1) / 2.0) / m;
    if (d <= m * a) return d;
  }
  return estimate;
}
}  // namespace

SafetyFilter::SafetyFilter(SafetyLimits limits, double period) : lim_(std::move(limits)), dt_(period) {
  if (!(period > 0)) throw std::invalid_argument("safety: the period must be > 0 s");
  last_ = Eigen::VectorXd::Zero(lim_.hardMin.size());
  lastStep_ = last_;
}

void SafetyFilter::reset(const Eigen::VectorXd& q) noexcept {
  // Start exactly where the arm is, even between a soft and a hard limit (no jump); the
  // filter then only lets it move back inside.
  for (int i = 0; i < last_.size(); ++i)
    last_[i] = std::clamp(std::isfinite(q[i]) ? q[i] : 0.0, lim_.hardMin[i], lim_.hardMax[i]);
  lastStep_.setZero();
}

std::uint16_t SafetyFilter::apply(const Eigen::VectorXd& desired, Eigen::VectorXd& command) noexcept {
  std::uint16_t flags = 0;
  const int n = static_cast<int>(last_.size());
  for (int i = 0; i < n; ++i) {
    // A hair under the limit: the controller checks the same limit on the targets it gets
    // as 32-bit floats, whose rounding would otherwise put a full-speed step just over it.
    const double vStep = lim_.velocity[i] * dt_ * (1 - kVelocityMargin);
    const double aStep = lim_.acceleration[i] * dt_ * dt_;
    double d = desired[i] - last_[i];
    if (!std::isfinite(d)) {  // NaN or inf from the controller: aim to hold
      d = 0;
      flags |= kNonFinite;
    }
    if (d > vStep) {
      d = vStep;
      flags |= kClampVelocity;
    }
    if (d < -vStep) {
      d = -vStep;
      flags |= kClampVelocity;
    }
    const double lo = lastStep_[i] - aStep, hi = lastStep_[i] + aStep;
    if (d > hi) {
      d = hi;
      flags |= kClampAcceleration;
    }
    if (d < lo) {
      d = lo;
      flags |= kClampAcceleration;
    }
    // Braking: after this step the arm must still stop before the soft limit with steps
    // shrinking by aStep each cycle (exact in discrete time, so braking never needs more).
    const double upMax = maxStepTowards(lim_.softMax[i] - last_[i], aStep);
    const double downMax = maxStepTowards(last_[i] - lim_.softMin[i], aStep);
    if (d > upMax) {
      d = upMax;
      flags |= kBraking;
    }
    if (d < -downMax) {
      d = -downMax;
      flags |= kBraking;
    }
    double q = last_[i] + d;
    // Last resort (braking keeps it from happening beyond rounding, which is not flagged).
    // An arm that starts outside the soft range may stay there but not go further out.
    const double top = std::max(lim_.softMax[i], last_[i]), bottom = std::min(lim_.softMin[i], last_[i]);
    if (q > top) {
      if (q - top > 1e-12) flags |= kClampPosition;
      q = top;
    }
    if (q < bottom) {
      if (bottom - q > 1e-12) flags |= kClampPosition;
      q = bottom;
    }
    lastStep_[i] = q - last_[i];
    last_[i] = q;
    command[i] = q;
  }
  return flags;
}

void SafetyFilter::hold(Eigen::VectorXd& command) noexcept {
  lastStep_.setZero();
  command = last_;
}

bool SafetyFilter::plausibleFeedback(const Eigen::VectorXd& q, const Eigen::VectorXd& lastGood, int cycles) const noexcept {
  for (int i = 0; i < q.size(); ++i)
    if (!(std::abs(q[i] - lastGood[i]) <= 2 * lim_.velocity[i] * dt_ * cycles + 0.01)) return false;
  return true;
}

int SafetyFilter::feedbackOutsideLimits(const Eigen::VectorXd& q, double tol) const noexcept {
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]) || q[i] < lim_.hardMin[i] - tol || q[i] > lim_.hardMax[i] + tol) return i;
  return -1;
}

}  // namespace wb::engine
