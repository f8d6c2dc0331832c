// SPDX-License-Identifier: Apache-2.0
#include "engine/Status.hpp"

namespace wb::engine {

const char* stopReasonName(StopReason r) noexcept {
  switch (r) {
    case StopReason::None: return "none";
    case StopReason::EStop: return "estop";
    case StopReason::Watchdog: return "watchdog";
    case StopReason::LinkLost: return "link_lost";
    case StopReason::LinkError: return "link_error";
    case StopReason::FeedbackLimit: return "feedback_limit";
    case StopReason::FollowingError: return "following_error";
    case StopReason::ControllerFault: return "controller_fault";
    case StopReason::GuiUnresponsive: return "gui_unresponsive";
  }
  return "unknown";
}

const char* stopReasonText(StopReason r) noexcept {
  switch (r) {
    case StopReason::None: return "running";
    case StopReason::EStop: return "E-stop pressed: motion stopped, holding position";
    case StopReason::Watchdog: return "watchdog: no feedback from the robot for too many cycles";
    case StopReason::LinkLost: return "link lost: too many consecutive exchanges without a reply";
    case StopReason::LinkError: return "link error: a command could not be sent";
    case StopReason::FeedbackLimit: return "the measured joint position is outside the hard limits";
    case StopReason::FollowingError: return "following error: the arm is too far from the commanded position";
    case StopReason::ControllerFault: return "the controller reported a fault (see the log)";
    case StopReason::GuiUnresponsive: return "the window stopped answering while the arm moved: motion stopped, holding position";
  }
  return "unknown";
}

}  // namespace wb::engine
