// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <optional>
#include <string>

#include "math/Transform.hpp"

namespace wb::model {

enum class JointType { Revolute, Prismatic };

struct JointLimits {
  double min = 0;           ///< rad or m
  double max = 0;           ///< rad or m
  double velocity = 0;      ///< rad/s or m/s (0: not given)
  double acceleration = 0;  ///< rad/s^2 or m/s^2 (0: not given)
};

/// Optional actuator data of a joint (used by the dynamics).
struct Motor {
  double rotorInertia = 0;         ///< Am [kg m^2], on the motor side
  double gearRatio = 1;            ///< Rm, q_motor = Rm * q
  double viscousFriction = 0;      ///< Fv [N m s/rad] (joint side)
  double coulombFriction = 0;      ///< Fd [N m] (joint side)
  double damping = 0;              ///< Bm [N m s/rad] (motor side)
  double torqueConstant = 0;       ///< Km [N m/A]
  double backEmfConstant = 0;      ///< Kb [V s/rad]
  double resistance = 0;           ///< Ra [ohm]
  double stiffness = 0;            ///< ks [N m/rad] of an elastic transmission (0: rigid)
  double transmissionDamping = 0;  ///< bs [N m s/rad] across the elastic transmission
};

/// The controller's position servo of one axis as the simulated controller models it:
/// a second-order response to the commanded position.
struct Servo {
  double naturalFrequency = 0;  ///< wn [rad/s]
  double damping = 0;           ///< zeta [-]
  /// What an axis without a `servo` entry is taken to have.
  static constexpr double kDefaultNaturalFrequency = 60.0, kDefaultDamping = 1.0;
};

/// The axis's motor encoder: counts per motor turn. The joint angle is
/// 2 pi * counts / (countsPerTurn * Rm), Rm the motor's gear ratio (1 without motor data).
struct Encoder {
  double countsPerTurn = kDefaultCountsPerTurn;
  /// Without an `encoder` entry one wrap of the 26-bit count (thesis appendix B) is taken as
  /// one motor turn: an assumption, stated wherever an angle is shown.
  static constexpr double kDefaultCountsPerTurn = 67108864.0;  // 2^26
};

/// One joint: T_parent_child(q) = pre * Motion(axis, q + offset) * post.
/// Every convention in a robot file maps onto this form (see resources/robots/README.md):
/// standard DH puts the joint first (pre = identity), modified DH and the axis-offset form
/// put the fixed part first (post = identity).
struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  math::Transform pre;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the frame after `pre`
  math::Transform post;
  double offset = 0;  ///< added to q before the motion (rad or m)
  JointLimits limits;
  std::optional<Motor> motor;
  std::optional<Servo> servo;
  std::optional<Encoder> encoder;
  /// Encoder counts per joint revolution (or per metre for a prismatic joint's motor turn).
  double countsPerJointTurn() const {
    return (encoder ? encoder->countsPerTurn : Encoder::kDefaultCountsPerTurn) * (motor ? motor->gearRatio : 1.0);
  }
  /// The servo, or the defaults when the file gives none.
  Servo servoOrDefault() const { return servo ? *servo : Servo{Servo::kDefaultNaturalFrequency, Servo::kDefaultDamping}; }

  // Derived by prepare(): with C a rotation taking z onto `axis`, preZ = pre * C and
  // postZ = C^T * post, so pre * Motion(axis, v) * post = preZ * Motion(z, v) * postZ and the
  // kinematic hot loops only ever turn about (or slide along) z.
  math::Transform preZ, postZ;
  bool postZIsIdentity = true;

  bool revolute() const { return type == JointType::Revolute; }
  /// Recompute the derived fields (RobotModel::compile calls it).
  void prepare();
};

}  // namespace wb::model
