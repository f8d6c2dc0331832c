// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robot controller as the simulated link and melfa-sim present it: it takes an absolute
// joint target every period, refuses what the maker's controller refuses (a target outside
// the joint ranges, a step beyond speed x period, non-finite values) by holding the previous
// target and reporting a status code, and moves each axis with its position servo: a
// second-order response (wn, zeta from the robot file's `servo`, default 60 rad/s, 1) that
// drives the rigid-body dynamics (torque = diag(M(q)) * servo acceleration + g(q), the
// cross-coupling left to the plant), integrated with RK4 at about 2 kHz.
#include <Eigen/Core>
#include <cstdint>
#include <array>
#include <memory>
#include <string>

#include "dynamics/DynamicsWorkspace.hpp"
#include "link/AxisResponse.hpp"
#include "link/IoBank.hpp"
#include "link/MelfaPacket.hpp"
#include "link/RobotLink.hpp"
#include "model/RobotModel.hpp"
#include "sim/Plant.hpp"

namespace wb::link {

/// Status codes the emulated controller returns for the last target.
enum TargetStatus : std::uint16_t {
  kTargetAccepted = 0,
  kTargetOutsideLimits = 1,
  kTargetStepTooLarge = 2,
  kTargetNonFinite = 3,
  kPacketMalformed = 4,
};
const char* targetStatusText(std::uint16_t code) noexcept;

class ControllerEmulator {
 public:
  ControllerEmulator(const model::RobotModel& m, double period);
  void reset(const Eigen::VectorXd& q) noexcept;
  /// Check and take a target for the next period; returns a TargetStatus code.
  std::uint16_t setTarget(const Joints& target) noexcept;
  /// Move the servos on by one period.
  void advance() noexcept;
  /// Let an axis answer as an identified model (see AxisResponse); false and a sentence when
  /// it does not fit (axis, sample time against the period, orders). Call before reset().
  [[nodiscard]] bool setAxisResponse(const AxisResponse& r, std::string& error);
  int identifiedAxes() const { return static_cast<int>(identifiedCount_); }

  /// The Mxt command filter (the robot program's `Mxt 1,1,<ms>`; the maker recommends 10 ms):
  /// a first-order lag of the target, reported as the filtered command (FJOINT, FPULSE, FPOSE).
  void setCommandFilter(double seconds) noexcept { filterTime_ = seconds > 0 ? seconds : 0; }
  /// One monitor value set, in the units of link/Monitor.hpp: JOINT the target, FJOINT the
  /// filtered target, FB_JOINT the measured joints; POSE types the tool pose of those;
  /// PULSE types those joints in encoder pulses; CMDCUR / FBKCUR the commanded and the
  /// delivered (1 ms current-loop lag) torque in % of the axis's rating.
  void monitorValues(std::uint16_t type, std::array<double, 8>& out) noexcept;
  /// Fill a reply's three monitor slots and its I/O fields as a request asks.
  void answerMonitor(const MelfaPacket& req, MelfaPacket& rep) noexcept;
  /// The torque that is 100 % on the current monitor: the axis's inertia in the ready pose
  /// times its maximum acceleration, plus its gravity load there (the simulated drive's
  /// rating; the maker's is not published).
  const Eigen::VectorXd& ratedTorque() const { return tauRated_; }
  const IoBank& io() const { return io_; }

  const model::RobotModel& model() const { return m_; }
  int dof() const { return m_.dof(); }
  double period() const { return dt_; }
  double time() const { return plant_.time(); }
  auto q() const { return plant_.q(); }
  auto qd() const { return plant_.qd(); }
  const Eigen::VectorXd& target() const { return target_; }
  std::uint64_t rejectedTargets() const { return rejected_; }

 private:
  const model::RobotModel& m_;
  double dt_;
  int substeps_;
  sim::Plant plant_;
  dynamics::DynamicsWorkspace ws_;
  Eigen::VectorXd wn_, zeta_, target_, tau_, g_;
  Eigen::MatrixXd M_;
  std::uint64_t rejected_ = 0;
  std::array<AxisFilter, model::kMaxJoints> filters_;
  std::array<bool, model::kMaxJoints> identified_{};
  std::size_t identifiedCount_ = 0;
  Eigen::VectorXd qPrev_;
  // Monitor state
  double filterTime_ = 10e-3;
  Eigen::VectorXd qFilt_, tauCmd_, tauFb_, tauRated_, countsPerRad_, qTmp_;
  IoBank io_;
};

}  // namespace wb::link
