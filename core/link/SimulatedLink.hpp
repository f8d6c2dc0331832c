// SPDX-License-Identifier: Apache-2.0
#pragma once
// The in-process robot: a ControllerEmulator answering at once. Each send() takes the target
// and moves the servos on by one period, so the link is deterministic and runs as fast as
// the engine asks (real or virtual time alike).
#include <memory>

#include "link/ControllerEmulator.hpp"
#include "link/RobotLink.hpp"

namespace wb::link {

class SimulatedLink final : public RobotLink {
 public:
  /// `model` must outlive the link. initial: the arm's position at open (the robot's ready pose when empty).
  SimulatedLink(const model::RobotModel& model, double period, Eigen::VectorXd initial = {});
  bool open(LinkFeedback& initial, std::string& error) override;
  LinkResult receive(LinkFeedback& fb, std::int64_t timeoutNs) noexcept override;
  LinkResult send(const LinkCommand& cmd) noexcept override;
  void close() noexcept override {}
  int dof() const noexcept override { return emu_.dof(); }
  double period() const noexcept override { return emu_.period(); }
  std::string describe() const override {
    return emu_.identifiedAxes() ? "sim (" + std::to_string(emu_.identifiedAxes()) + " identified axes)" : "sim";
  }
  const ControllerEmulator& emulator() const { return emu_; }
  void setMonitorTypes(const MonitorTypes& types) noexcept override { monitor_ = types; }
  void setIoWindow(std::uint16_t top) noexcept override { io_.setWindow(top); }
  bool writeOutputs(const IoWrite& w) noexcept override { return io_.requestWrite(w); }
  /// An axis answering as an identified model (before open).
  [[nodiscard]] bool setAxisResponse(const AxisResponse& r, std::string& error) { return emu_.setAxisResponse(r, error); }

 private:
  void fill(LinkFeedback& fb) const noexcept;
  /// The monitor and I/O go through the same packet fields melfa-sim answers.
  void exchangeMonitor() noexcept;
  ControllerEmulator emu_;
  Eigen::VectorXd initial_;
  std::uint16_t lastStatus_ = kTargetAccepted;
  std::uint32_t counter_ = 0;
  MonitorTypes monitor_ = kDefaultMonitorTypes;
  IoSchedule io_;
  MonitorValues values_{};
};

}  // namespace wb::link
