// SPDX-License-Identifier: Apache-2.0
#pragma once
// One engine cycle as it is logged (plain data, fixed size; goes through the sample ring).
#include <array>
#include <cstdint>

#include "model/Joints.hpp"
#include "engine/Status.hpp"
#include "link/Monitor.hpp"

namespace wb::engine {

struct CycleSample {
  std::uint64_t cycle = 0;
  double t = 0;  ///< s since the run started (scheduled wake)
  int dof = 0;
  model::Joints q{}, qd{};  ///< measured (rad, rad/s)
  model::Joints qRef{};     ///< the controller's reference
  model::Joints qCmd{};     ///< what was sent to the robot after safety
  std::uint16_t flags = 0;  ///< SampleFlag bits
  StopReason stop = StopReason::None;
  std::int64_t wakeLatencyNs = 0;  ///< actual - scheduled wake
  std::int64_t computeNs = 0;      ///< wake to the command sent
  std::int64_t periodNs = 0;       ///< since the previous wake
  link::MonitorValues monitor{};   ///< the servo monitor slots of this cycle's feedback
  link::IoState io{};              ///< the I/O the controller last reported
};

}  // namespace wb::engine
