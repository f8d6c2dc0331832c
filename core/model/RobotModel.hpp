// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>
#include <vector>

#include "model/CompiledChain.hpp"
#include "model/Joint.hpp"
#include "model/LinkInertia.hpp"
#include "model/LinkVisual.hpp"

namespace wb::model {

enum class Convention { StandardDH, ModifiedDH, AxisOffset };
const char* conventionName(Convention c);

/// A constant description of an open serial chain, everything in SI units.
/// Link 0 is the fixed base; link i (1..dof) moves with joint i.
struct RobotModel {
  std::string name;
  std::string displayName;
  std::string source;    ///< where the numbers come from
  std::string filePath;  ///< the file it was loaded from (empty if built in code)
  Convention convention = Convention::StandardDH;
  math::Transform base;  ///< world -> frame 0
  math::Transform tool;  ///< last link frame -> tool (identity when the robot has none)
  bool hasTool = false;
  Eigen::Vector3d gravity{0, 0, -9.81};
  /// Tool orientation the trajectory presets hold (default: tool z pointing down).
  Eigen::Matrix3d presetOrientation = (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  std::vector<Joint> joints;
  /// The pose a simulated arm starts in and jog's Home goes to (robot file `ready_pose`;
  /// empty: homeConfiguration()).
  Eigen::VectorXd ready;
  std::vector<LinkInertia> links;  ///< dof + 1 entries, [0] = base
  /// Empty, or dof + 1 lists (link i's visuals in link frame i; [0] = base).
  std::vector<std::vector<LinkVisual>> visuals;
  /// What an import could not carry over or changed (lumped links, assumed ranges...).
  std::vector<std::string> importNotes;
  CompiledChain chain;  ///< derived by compile(); what the hot loops read

  /// Rebuild `chain` (and each joint's preZ/postZ); call after editing base, joints, links or tool.
  void compile();

  int dof() const { return static_cast<int>(joints.size()); }
  /// q clamped into the joint limits.
  Eigen::VectorXd clampToLimits(const Eigen::VectorXd& q) const;
  /// Index of the first joint outside its limits (with tolerance), or -1.
  int firstJointOutsideLimits(const Eigen::VectorXd& q, double tol = 1e-9) const;
  /// A configuration inside the limits: 0 where allowed, else the middle of the range.
  Eigen::VectorXd homeConfiguration() const;
  /// `ready` when the file gives one, else homeConfiguration().
  Eigen::VectorXd readyPose() const { return ready.size() == dof() ? ready : homeConfiguration(); }
};

}  // namespace wb::model
