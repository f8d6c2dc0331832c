// SPDX-License-Identifier: Apache-2.0
#pragma once
// The NMPC as a motion on the engine, as the controller explorer's *Run NMPC live* asks for
// it: the same joint sweep the explorer's offline runs track (from where the arm is now),
// any of its solvers (powell, lm, or the full-horizon MPC ddp), a horizon preset, the typed spheres, and the cameras' obstacles when a feed
// is given.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "model/RobotModel.hpp"
#include "nmpc/NmpcMotion.hpp"
#include "nmpc/Sphere.hpp"

namespace wb::nmpc {

struct LiveNmpcRequest {
  std::string solver = "powell";  ///< "powell", "lm" or "ddp"
  std::string horizon = "20ms";   ///< a Horizon preset
  std::vector<Sphere> spheres;
  std::shared_ptr<world::ObstacleFeed> feed;  ///< may be null
  std::shared_ptr<PlannedPathFeed> plan;      ///< ddp: its planned tool path each cycle (may be null)
  double speed = 0.5;                         ///< share of the joint limits the sweep uses
};

struct LiveNmpc {
  std::shared_ptr<NmpcMotion> motion;
  double duration = 0;  ///< s, the sweep's
};

/// Throws std::invalid_argument naming an unknown solver or horizon preset, or a start pose
/// of the wrong size.
[[nodiscard]] LiveNmpc makeLiveNmpc(std::shared_ptr<const model::RobotModel> m, const Eigen::VectorXd& q0,
                                    const LiveNmpcRequest& req);

}  // namespace wb::nmpc
