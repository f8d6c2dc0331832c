// SPDX-License-Identifier: Apache-2.0
#include "ident/Excitation.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "link/ControllerEmulator.hpp"

namespace wb::ident {

bool parseSignal(const std::string& name, Signal& out) {
  if (name == "step") out = Signal::Step;
  else if (name == "square") out = Signal::Square;
  else if (name == "prbs") out = Signal::Prbs;
  else if (name == "chirp") out = Signal::Chirp;
  else return false;
  return true;
}

const char* signalName(Signal s) {
  switch (s) {
    case Signal::Step: return "step";
    case Signal::Square: return "square";
    case Signal::Prbs: return "prbs";
    case Signal::Chirp: return "chirp";
  }
  return "?";
}

Eigen::VectorXd excitationSignal(const ExcitationOptions& o, double dt, Eigen::Index n) {
  Eigen::VectorXd s(n);
  std::uint32_t reg = (o.seed & 0x3FF) ? (o.seed & 0x3FF) : 1;  // 10-bit LFSR, taps 10 and 7: period 1023
  double bitLeft = 0;
  int bit = 1;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    switch (o.signal) {
      case Signal::Step: s[k] = t >= o.stepAt ? o.amplitude : 0.0; break;
      case Signal::Square: s[k] = std::fmod(t, o.period) < 0.5 * o.period ? o.amplitude : -o.amplitude; break;
      case Signal::Prbs:
        if (bitLeft <= 0) {
          const std::uint32_t nb = ((reg >> 9) ^ (reg >> 6)) & 1u;
          reg = ((reg << 1) | nb) & 0x3FF;
          bit = (reg & 1u) ? 1 : -1;
          bitLeft += o.bitTime;
        }
        bitLeft -= dt;
        s[k] = bit * o.amplitude;
        break;
      case Signal::Chirp: {
        const double k1 = (o.f1 - o.f0) / o.duration;
        s[k] = o.amplitude * std::sin(2 * M_PI * (o.f0 * t + 0.5 * k1 * t * t));
        break;
      }
    }
  }
  return s;
}

IdData ExcitationRun::data() const { return {target, q, dt}; }

ExcitationRun runExcitation(const model::RobotModel& m, int axis, const ExcitationOptions& o, double period,
                            const Eigen::VectorXd& start) {
  if (axis < 1 || axis > m.dof())
    throw std::invalid_argument("excite: axis " + std::to_string(axis) + " is not one of the " + m.name + "'s 1.." +
                                std::to_string(m.dof()));
  if (!(o.duration > 0 && o.duration <= 600)) throw std::invalid_argument("excite: the duration must be in (0, 600] s");
  if (!(o.amplitude > 0)) throw std::invalid_argument("excite: the amplitude must be > 0");
  if (o.signal == Signal::Square && !(o.period > 2 * period))
    throw std::invalid_argument("excite: the square wave's period is too short");
  if (o.signal == Signal::Prbs && !(o.bitTime >= period))
    throw std::invalid_argument("excite: the PRBS bit time must be at least one period");
  if (o.signal == Signal::Chirp && !(o.f0 > 0 && o.f1 > o.f0 && o.f1 < 0.5 / period))
    throw std::invalid_argument("excite: the chirp needs 0 < f0 < f1 < half the sample rate");
  Eigen::VectorXd q0 = start.size() == m.dof() ? start : m.readyPose();
  link::ControllerEmulator emu(m, period);
  emu.reset(q0);
  const int j = axis - 1;
  const auto& lim = m.joints[static_cast<std::size_t>(j)].limits;
  ExcitationRun r;
  r.dt = period;
  const auto n = static_cast<Eigen::Index>(std::llround(o.duration / period));
  const Eigen::VectorXd s = excitationSignal(o, period, n);
  const double lo = lim.min + 0.01 * (lim.max - lim.min), hi = lim.max - 0.01 * (lim.max - lim.min);
  if (q0[j] + s.maxCoeff() > hi || q0[j] + s.minCoeff() < lo)
    r.warnings.push_back("excite: the signal is clipped to axis " + std::to_string(axis) + "'s range");
  // The controller refuses a step beyond speed x period: ramp at 90 % of it instead.
  const double maxStep = 0.9 * lim.velocity * period;
  r.target.resize(n);
  r.q.resize(n);
  r.qd.resize(n);
  link::Joints target{};
  double last = q0[j];
  for (Eigen::Index k = 0; k < n; ++k) {
    const double want = std::clamp(q0[j] + s[k], lo, hi);
    const double next = maxStep > 0 ? last + std::clamp(want - last, -maxStep, maxStep) : want;
    for (int i = 0; i < m.dof(); ++i) target[i] = q0[i];
    target[j] = next;
    if (emu.setTarget(target) == link::kTargetAccepted) last = next;
    emu.advance();
    r.t.push_back(static_cast<double>(k) * period);
    r.target[k] = last;
    r.q[k] = emu.q()[j];
    r.qd[k] = emu.qd()[j];
  }
  return r;
}

void writeExcitationCsv(const ExcitationRun& r, int axis, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot be written");
  const std::string n = std::to_string(axis);
  out << "t_s,q_cmd" << n << "_rad,q" << n << "_rad,qd" << n << "_rad_per_s\n";
  char buf[160];
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    std::snprintf(buf, sizeof buf, "%.6f,%.9g,%.9g,%.9g\n", r.t[k], r.target[i], r.q[i], r.qd[i]);
    out << buf;
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace wb::ident
