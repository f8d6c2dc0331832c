// SPDX-License-Identifier: Apache-2.0
#pragma once
// Status enums of the engine cycle (the cycle reports, it never throws).
#include <cstdint>

namespace wb::engine {

/// Why the engine stopped commanding motion (None while it runs normally).
enum class StopReason : std::uint8_t {
  None = 0,
  EStop,            ///< the E-stop button or key
  Watchdog,         ///< no feedback for the configured number of cycles
  LinkLost,         ///< the link declared the controller lost
  LinkError,        ///< the link failed to send
  FeedbackLimit,    ///< the measured position is outside the hard joint limits
  FollowingError,   ///< measured and commanded positions too far apart
  ControllerFault,  ///< the controller reported a fault (e.g. a trajectory not starting at the arm)
  GuiUnresponsive,  ///< the window that started the motion stopped answering (liveness heartbeat)
};
/// The last reason, for tables indexed by reason.
constexpr StopReason kLastStopReason = StopReason::GuiUnresponsive;
const char* stopReasonName(StopReason r) noexcept;
/// A sentence for the user.
const char* stopReasonText(StopReason r) noexcept;

/// Per-cycle flags in the sample (bit set).
enum SampleFlag : std::uint16_t {
  kFeedbackOk = 1 << 0,            ///< feedback arrived this cycle
  kClampPosition = 1 << 1,         ///< safety clamped the command into the soft limits
  kClampVelocity = 1 << 2,         ///< ... to the per-cycle step limit
  kClampAcceleration = 1 << 3,     ///< ... to the acceleration limit
  kBraking = 1 << 4,               ///< ... to the speed that still stops before a soft limit
  kNonFinite = 1 << 5,             ///< the controller produced NaN or inf: the command was held
  kStopped = 1 << 6,               ///< the engine is stopped and holds the last command
  kOverrun = 1 << 7,               ///< this cycle woke after the next deadline had passed
  kMotionDone = 1 << 8,            ///< the controller finished its task (e.g. end of the trajectory)
  kRejectedByController = 1 << 9,  ///< the robot controller reported it rejected the last target
};

}  // namespace wb::engine
