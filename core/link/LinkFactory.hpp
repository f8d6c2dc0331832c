// SPDX-License-Identifier: Apache-2.0
#pragma once
// Links by name: "sim" (the in-process controller) or "melfa://HOST[:PORT]" (UDP, port
// 10000 by default). Used by the CLI and the GUI alike.
#include <memory>
#include <string>

#include <vector>

#include "link/AxisResponse.hpp"
#include "link/RobotLink.hpp"
#include "model/RobotModel.hpp"

namespace wb::link {

struct LinkOptions {
  double period = 3.5e-3;             ///< s
  int lostAfter = 100;                ///< consecutive missing replies (MELFA)
  double openTimeout = 1.0;           ///< s (MELFA)
  Eigen::VectorXd simStart;           ///< the simulated arm's start pose (empty: the robot's ready pose)
  std::vector<AxisResponse> simAxes;  ///< simulated axes that answer as identified models
};

/// Null with `error` set ("unknown link 'x' (sim or melfa://HOST:PORT)", a bad address...).
std::unique_ptr<RobotLink> makeLink(const std::string& spec, const model::RobotModel& m, const LinkOptions& o,
                                    std::string& error);

}  // namespace wb::link
