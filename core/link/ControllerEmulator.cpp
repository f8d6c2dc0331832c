#include "link/ControllerEmulator.hpp"

#include <cmath>
#include <stdexcept>

#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"

namespace wb::link {

const char* targetStatusText(std::uint16_t code) noexcept {
  switch (code) {
    case kTargetAccepted: return "accepted";
    case kTargetOutsideLimits: return "target outside the joint limits";
    case kTargetStepTooLarge: return "target step beyond the per-cycle speed limit";
    case kTargetNonFinite: return "target not a finite number";
    case kPacketMalformed: return "malformed packet";
  }
  return "unknown status";
}

namespace {
sim::PlantOptions plantOptions() {
  sim::PlantOptions o;
  o.kind = sim::PlantKind::Rigid;
  o.method = sim::Method::Ode4;
  o.substeps = 1;
  return o;
}
}  // namespace

ControllerEmulator::ControllerEmulator(const model::RobotModel& m, double period)
    : m_(m), dt_(period), plant_(m, plantOptions()), ws_(m) {
  if (!(period > 0)) throw std::invalid_argument("controller emulator: the period must be > 0 s");
  if (m.dof() > engine::ArmState::kMaxJoints) throw std::invalid_argument("controller emulator: more than 8 joints");
  substeps_ = std::max(1, static_cast<int>(std::ceil(period / 0.5e-3)));
  const int n = m.dof();
  wn_.resize(n);
  zeta_.resize(n);
  for (int i = 0; i < n; ++i) {
    const model::Servo s = m.joints[static_cast<std::size_t>(i)].servoOrDefault();
    wn_[i] = s.naturalFrequency;
    zeta_[i] = s.damping;
  }
  tau_ = Eigen::VectorXd::Zero(n);
  g_ = Eigen::VectorXd::Zero(n);
  M_ = Eigen::MatrixXd::Zero(n, n);
  reset(m.readyPose());
}

void ControllerEmulator::reset(const Eigen::VectorXd& q) noexcept {
  plant_.reset(q, Eigen::VectorXd::Zero(m_.dof()));
  target_ = q;
}

std::uint16_t ControllerEmulator::setTarget(const Joints& target) noexcept {
  const int n = m_.dof();
  std::uint16_t status = kTargetAccepted;
  for (int i = 0; i < n && status == kTargetAccepted; ++i) {
    const auto& l = m_.joints[static_cast<std::size_t>(i)].limits;
    const double v = target[static_cast<std::size_t>(i)];
    if (!std::isfinite(v)) status = kTargetNonFinite;
    else if (v < l.min - 1e-9 || v > l.max + 1e-9) status = kTargetOutsideLimits;
    else if (l.velocity > 0 && std::abs(v - target_[i]) > l.velocity * dt_ * (1 + 1e-6) + 1e-9) status = kTargetStepTooLarge;
  }
  if (status != kTargetAccepted) {
    ++rejected_;
    return status;
  }
  for (int i = 0; i < n; ++i) target_[i] = target[static_cast<std::size_t>(i)];
  return status;
}

void ControllerEmulator::advance() noexcept {
  const double h = dt_ / substeps_;
  for (int s = 0; s < substeps_; ++s) {
    const auto q = plant_.q();
    const auto qd = plant_.qd();
    dynamics::massMatrix(m_, q, ws_, M_);
    dynamics::gravityTorque(m_, q, ws_, g_);
    for (int i = 0; i < m_.dof(); ++i) {
      const double a = wn_[i] * wn_[i] * (target_[i] - q[i]) - 2 * zeta_[i] * wn_[i] * qd[i];
      tau_[i] = M_(i, i) * a + g_[i];
    }
    plant_.step(tau_, h);
  }
}

}  // namespace wb::link
