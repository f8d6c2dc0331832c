// SPDX-License-Identifier: Apache-2.0
#include "link/SimulatedLink.hpp"

namespace wb::link {

SimulatedLink::SimulatedLink(const model::RobotModel& model, double period, Eigen::VectorXd initial)
    : emu_(model, period), initial_(initial.size() ? std::move(initial) : model.readyPose()) {}

bool SimulatedLink::open(LinkFeedback& initial, std::string& error) {
  if (initial_.size() != emu_.dof()) {
    error = "simulated link: initial position has " + std::to_string(initial_.size()) + " values, the robot has " +
            std::to_string(emu_.dof()) + " joints";
    return false;
  }
  const int bad = emu_.model().firstJointOutsideLimits(initial_);
  if (bad >= 0) {
    error = "simulated link: initial position of joint " + emu_.model().joints[static_cast<std::size_t>(bad)].name +
            " is outside its limits";
    return false;
  }
  emu_.reset(initial_);
  counters_ = {};
  counter_ = 0;
  exchangeMonitor();
  fill(initial);
  return true;
}

void SimulatedLink::fill(LinkFeedback& fb) const noexcept {
  fb.q.fill(0);
  const auto q = emu_.q();
  for (int i = 0; i < emu_.dof(); ++i) fb.q[static_cast<std::size_t>(i)] = q[i];
  fb.counter = counter_;
  fb.missed = 0;
  fb.status = lastStatus_;
  fb.monitor = values_;
  fb.io = io_.state();
}

void SimulatedLink::exchangeMonitor() noexcept {
  MelfaPacket req, rep;
  for (std::size_t k = 0; k < req.monitor.size(); ++k) req.monitor[k].type = monitor_[k];
  io_.fill(req);
  emu_.answerMonitor(req, rep);
  for (std::size_t k = 0; k < rep.monitor.size(); ++k) {
    values_[k].type = rep.monitor[k].type;
    readSlot(rep.monitor[k].type, rep.monitor[k].dat, values_[k].v);
  }
  io_.take(rep);
}

LinkResult SimulatedLink::receive(LinkFeedback& fb, std::int64_t) noexcept {
  fill(fb);
  ++counters_.received;
  return LinkResult::Ok;
}

LinkResult SimulatedLink::send(const LinkCommand& cmd) noexcept {
  lastStatus_ = emu_.setTarget(cmd.q);
  if (lastStatus_ != kTargetAccepted) ++counters_.rejected;
  emu_.advance();
  exchangeMonitor();
  ++counter_;
  ++counters_.sent;
  return LinkResult::Ok;
}

}  // namespace wb::link
