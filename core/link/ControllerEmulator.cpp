// SPDX-License-Identifier: Apache-2.0
#include "link/ControllerEmulator.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "link/Monitor.hpp"
#include "math/Rotation.hpp"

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
  if (m.dof() > model::kMaxJoints)
    throw std::invalid_argument("controller emulator: more than " + std::to_string(model::kMaxJoints) + " joints");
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
  tauCmd_ = tauFb_ = Eigen::VectorXd::Zero(n);
  tauRated_.resize(n);
  countsPerRad_.resize(n);
  qTmp_ = Eigen::VectorXd::Zero(n);
  {
    const Eigen::VectorXd ready = m.readyPose();
    dynamics::massMatrix(m, ready, ws_, M_);
    dynamics::gravityTorque(m, ready, ws_, g_);
    for (int i = 0; i < n; ++i) {
      const auto& j = m.joints[static_cast<std::size_t>(i)];
      const double acc = j.limits.acceleration > 0 ? j.limits.acceleration : 10.0;
      tauRated_[i] = std::max(0.1, M_(i, i) * acc + std::abs(g_[i]));
      countsPerRad_[i] = j.countsPerJointTurn() / (j.revolute() ? 2 * M_PI : 1.0);
    }
  }
  reset(m.readyPose());
}

void ControllerEmulator::reset(const Eigen::VectorXd& q) noexcept {
  plant_.reset(q, Eigen::VectorXd::Zero(m_.dof()));
  target_ = q;
  qPrev_ = q;
  qFilt_ = q;
  if (tauCmd_.size() == q.size()) tauCmd_.setZero(), tauFb_.setZero();
  for (int i = 0; i < m_.dof(); ++i)
    if (identified_[static_cast<std::size_t>(i)]) filters_[static_cast<std::size_t>(i)].reset(q[i]);
}

bool ControllerEmulator::setAxisResponse(const AxisResponse& r, std::string& error) {
  const std::string what = "identified axis " + std::to_string(r.axis + 1) + (r.source.empty() ? "" : " (" + r.source + ")");
  if (r.axis < 0 || r.axis >= m_.dof()) {
    error = what + ": the " + m_.name + " has axes 1.." + std::to_string(m_.dof());
    return false;
  }
  if (!(r.dt > 0) || std::abs(r.dt - dt_) > 1e-6 * dt_) {
    error = what + ": the model is sampled at " + std::to_string(r.dt * 1e3) + " ms, the link runs at " +
            std::to_string(dt_ * 1e3) + " ms (identify it at the link's period)";
    return false;
  }
  if (r.nNum < 1 || r.nDen < 1 || r.nNum > AxisResponse::kMax || r.nDen > AxisResponse::kMax || r.den[0] == 0) {
    error = what + ": want 1.." + std::to_string(AxisResponse::kMax) + " coefficients in each polynomial and den[0] != 0";
    return false;
  }
  const auto i = static_cast<std::size_t>(r.axis);
  filters_[i].configure(r);
  if (!identified_[i]) ++identifiedCount_;
  identified_[i] = true;
  filters_[i].reset(plant_.q()[r.axis]);
  return true;
}

namespace {
// Targets arrive as 32-bit floats: two of them near |v| differ from the doubles they were
// made from by up to one float step each, so a step at the speed limit may read that much over.
double floatRounding(double v) noexcept {
  return 2.0 * std::numeric_limits<float>::epsilon() * std::max(1.0, std::abs(v));
}
}  // namespace

std::uint16_t ControllerEmulator::setTarget(const Joints& target) noexcept {
  const int n = m_.dof();
  std::uint16_t status = kTargetAccepted;
  for (int i = 0; i < n && status == kTargetAccepted; ++i) {
    const auto& l = m_.joints[static_cast<std::size_t>(i)].limits;
    const double v = target[static_cast<std::size_t>(i)];
    if (!std::isfinite(v)) status = kTargetNonFinite;
    else if (v < l.min - 1e-9 || v > l.max + 1e-9) status = kTargetOutsideLimits;
    else if (l.velocity > 0 && std::abs(v - target_[i]) > l.velocity * dt_ * (1 + 1e-6) + floatRounding(v))
      status = kTargetStepTooLarge;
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
  tauCmd_.setZero();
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
    tauCmd_ += tau_ / substeps_;  // the period's mean: what a drive reporting once per cycle shows
  }
  // The drive's current loop: a 1 ms lag behind the commanded torque.
  tauFb_ += (tauCmd_ - tauFb_) * (1 - std::exp(-dt_ / 1e-3));
  if (filterTime_ > 0) qFilt_ += (target_ - qFilt_) * (1 - std::exp(-dt_ / filterTime_));
  else qFilt_ = target_;
  if (identifiedCount_ == 0) return;
  // Identified axes answer as their model (the rate by difference); the others feel them
  // through the rigid body from the next period on.
  for (int i = 0; i < m_.dof(); ++i) {
    if (!identified_[static_cast<std::size_t>(i)]) continue;
    const double y = filters_[static_cast<std::size_t>(i)].step(target_[i]);
    plant_.setJoint(i, y, (y - qPrev_[i]) / dt_);
    qPrev_[i] = y;
  }
}

}  // namespace wb::link

namespace wb::link {

void ControllerEmulator::monitorValues(std::uint16_t type, std::array<double, 8>& out) noexcept {
  out.fill(0);
  const int n = m_.dof();
  using namespace melfa;
  auto joints = [&](std::uint16_t t) -> const Eigen::VectorXd& {
    if (t == kJoint || t == kPose || t == kPulse) return target_;
    if (t == kFJoint || t == kFPose || t == kFPulse) return qFilt_;
    qTmp_ = plant_.q();
    return qTmp_;
  };
  switch (type) {
    case kCmdCurrent:
    case kFbCurrent: {
      const Eigen::VectorXd& tau = type == kCmdCurrent ? tauCmd_ : tauFb_;
      for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = std::round(100.0 * tau[i] / tauRated_[i]);
      return;
    }
    case kJoint:
    case kFJoint:
    case kFbJoint: {
      const Eigen::VectorXd& q = joints(type);
      for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = q[i];
      return;
    }
    case kPulse:
    case kFPulse:
    case kFbPulse: {
      const Eigen::VectorXd& q = joints(type);
      for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = std::round(q[i] * countsPerRad_[i]);
      return;
    }
    case kPose:
    case kFPose:
    case kFbPose: {
      const Eigen::VectorXd& q = joints(type);
      kinematics::forwardKinematics(m_, q, ws_.kin, false);
      const math::Transform& T = ws_.kin.tool;
      const Eigen::Vector3d rpy = math::rotationToRpy(T.R);
      for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(k)] = T.p[k] * 1e3;
      for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(3 + k)] = rpy[k];
      return;
    }
    default: return;
  }
}

void ControllerEmulator::answerMonitor(const MelfaPacket& req, MelfaPacket& rep) noexcept {
  for (std::size_t k = 0; k < rep.monitor.size(); ++k) {
    const std::uint16_t t = req.monitor[k].type;
    rep.monitor[k] = {};
    if (t == melfa::kNone || t > melfa::kFbCurrent) continue;
    std::array<double, 8> v;
    monitorValues(t, v);
    rep.monitor[k].type = t;
    writeSlot(t, v, rep.monitor[k].dat);
  }
  io_.answer(req, rep, time());
}

}  // namespace wb::link
