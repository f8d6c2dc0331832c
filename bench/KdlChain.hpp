// SPDX-License-Identifier: Apache-2.0
#pragma once
// The same robot as an Orocos KDL chain: the peer the benchmarks measure against and a second,
// independent implementation the tests compare with. Joint i becomes one KDL segment whose
// joint turns about the line through pre.p along pre.R * axis. KDL takes the tip frame at
// joint value 0 (offset included), pre * Motion(offset) * post, so that its segment pose(q) is
// pre * Motion(q + offset) * post as ours; the tool is a final fixed segment.
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include <Eigen/Geometry>

#include "model/RobotModel.hpp"

namespace wb::bench {

inline KDL::Frame toKdl(const math::Transform& T) {
  return KDL::Frame(KDL::Rotation(T.R(0, 0), T.R(0, 1), T.R(0, 2), T.R(1, 0), T.R(1, 1), T.R(1, 2), T.R(2, 0), T.R(2, 1),
                                  T.R(2, 2)),
                    KDL::Vector(T.p.x(), T.p.y(), T.p.z()));
}

inline KDL::Chain toKdlChain(const model::RobotModel& m) {
  KDL::Chain chain;
  if (!(m.base.R.isIdentity() && m.base.p.isZero())) chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), toKdl(m.base)));
  for (int i = 0; i < m.dof(); ++i) {
    const model::Joint& j = m.joints[i];
    const Eigen::Vector3d a = j.pre.R * j.axis;
    const KDL::Joint joint(j.name, KDL::Vector(j.pre.p.x(), j.pre.p.y(), j.pre.p.z()), KDL::Vector(a.x(), a.y(), a.z()),
                           j.revolute() ? KDL::Joint::RotAxis : KDL::Joint::TransAxis, 1.0, j.offset);
    const model::LinkInertia& l = m.links[i + 1];
    const KDL::RotationalInertia Ic(l.inertia(0, 0), l.inertia(1, 1), l.inertia(2, 2), l.inertia(0, 1), l.inertia(0, 2),
                                    l.inertia(1, 2));
    math::Transform atZero;
    if (j.revolute()) atZero.R = Eigen::AngleAxisd(j.offset, j.axis).toRotationMatrix();
    else atZero.p = j.axis * j.offset;
    chain.addSegment(KDL::Segment(j.name, joint, toKdl(j.pre * atZero * j.post),
                                  KDL::RigidBodyInertia(l.mass, KDL::Vector(l.com.x(), l.com.y(), l.com.z()), Ic)));
  }
  if (m.hasTool) chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), toKdl(m.tool)));
  return chain;
}

inline KDL::JntArray toKdl(const Eigen::VectorXd& q) {
  KDL::JntArray a(static_cast<unsigned>(q.size()));
  a.data = q;
  return a;
}

}  // namespace wb::bench
