// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>

#include "kinematics/ForwardKinematics.hpp"
#include "math/Rotation.hpp"
#include "model/RobotLoader.hpp"
#include "trajectory/ErrorAnalysis.hpp"
#include "trajectory/JointTrajectory.hpp"
#include "trajectory/Knots.hpp"
#include "trajectory/Preset.hpp"

using namespace wb;
using namespace wb::trajectory;
using Eigen::VectorXd;

namespace {

const Eigen::Matrix3d kDown = math::rotX(M_PI);  // tool pointing down

struct Case {
  std::string robot;
  std::shared_ptr<CartesianPath> path;
  int knots;
};

std::vector<Case> cases() {
  return {
      {"irp6", std::make_shared<LinePath>(Eigen::Vector3d(0.1, 0.3, 0.3), Eigen::Vector3d(0.6, 0.6, 0.6), 1.0), 11},
      {"irp6", std::make_shared<HelixPath>(Eigen::Vector3d(0.5, 0, 0.5), 0.1, 0.1, 0.05, 1.0), 6},
      {"irp6",
       std::make_shared<EllipsePath>(Eigen::Vector3d(0.6, 0, 0.6), Eigen::Vector3d(0.58, 0.58, 0.58),
                                     Eigen::Vector3d(1.5, 0.5, 1), 0.3, 0.1, 1.0),
       11},
      {"rv2f", std::make_shared<HelixPath>(Eigen::Vector3d(0.35, 0, 0.3), 0.08, 0.08, 0.05, 1.0), 6},
  };
}

}  // namespace

TEST(Paths, EllipseIsOrthonormalisedWithAWarning) {
  EllipsePath e({0.6, 0, 0.6}, {0.58, 0.58, 0.58}, {1.5, 0.5, 1}, 0.3, 0.1, 1.0);
  EXPECT_NEAR(e.u().norm(), 1.0, 1e-15);
  EXPECT_NEAR(e.v().norm(), 1.0, 1e-15);
  EXPECT_NEAR(e.u().dot(e.v()), 0.0, 1e-15);
  EXPECT_TRUE(e.u().isApprox(Eigen::Vector3d(1, 1, 1).normalized(), 1e-12));  // U first
  ASSERT_EQ(e.warnings().size(), 1u);
  EXPECT_NE(e.warnings()[0].find("Gram-Schmidt"), std::string::npos);
  EllipsePath clean({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.2, 0.1, 1.0);
  EXPECT_TRUE(clean.warnings().empty());
}

TEST(Presets, ShippedRv2fPresetsLoadCleanAndTheThesisEllipseStillWarns) {
  const auto m = model::loadRobot("rv2f");
  int rv2f = 0;
  for (const auto& name : listPresets()) {
    if (name.rfind("rv2f-", 0) != 0) continue;
    ++rv2f;
    const Preset p = loadPreset(name, "rv2f");
    const auto path = makePath(p.path);
    EXPECT_TRUE(path->warnings().empty()) << name << ": " << path->warnings().front();
    const Knots k = solveKnots(m, *path, m.presetOrientation, p.knots, p.placement, m.readyPose());
    for (const auto& w : k.warnings) ADD_FAILURE() << name << ": " << w;
  }
  EXPECT_GE(rv2f, 3) << "line, helix and ellipse ship for the RV-2F";
  // The RV-2F ellipse is the thesis one, scaled: same plane, axes and a = 3 b.
  const auto e = std::dynamic_pointer_cast<EllipsePath>(makePath(loadPreset("rv2f-ellipse", "rv2f").path));
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->u().isApprox(Eigen::Vector3d(1, 1, 1).normalized(), 1e-12));
  EXPECT_TRUE(e->v().isApprox(Eigen::Vector3d(1, -1, 0).normalized(), 1e-12));
  EXPECT_NEAR((e->position(0) - e->position(0.5)).norm(), 2 * 0.12, 1e-12);  // across the major axis
  EXPECT_NEAR((e->position(0.25) - e->position(0.75)).norm(), 2 * 0.04, 1e-12);
  // The thesis's own numbers are neither unit nor orthogonal: its preset keeps saying so.
  const auto thesis = makePath(loadPreset("irp6-ellipse", "irp6").path);
  ASSERT_EQ(thesis->warnings().size(), 1u);
  EXPECT_NE(thesis->warnings()[0].find("U has length"), std::string::npos) << thesis->warnings()[0];
}

TEST(Paths, DerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (const auto& c : cases())
    for (double t : {0.01, 0.13, 0.5, 0.77}) {
      const auto& p = *c.path;
      const double a = t - h, b = t + h;
      EXPECT_LT((p.velocity(t) - (p.position(b) - p.position(a)) / (b - a)).norm(), 1e-6) << p.kind();
      EXPECT_LT((p.acceleration(t) - (p.velocity(b) - p.velocity(a)) / (b - a)).norm(), 1e-5) << p.kind();
    }
}

TEST(Paths, BadParametersAreRefused) {
  EXPECT_THROW(LinePath({0, 0, 0}, {1, 0, 0}, -1.0), std::invalid_argument);
  EXPECT_THROW(LinePath({0, 0, 0}, {0, 0, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(HelixPath({0, 0, 0}, 0.0, 0.1, 0.05, 1.0), std::invalid_argument);
  EXPECT_THROW(EllipsePath({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, 0.2, 0.1, 1.0), std::invalid_argument);
}

TEST(Knots, CurvaturePlacementCrowdsTheBends) {
  // Ellipse with a = 3 b: curvature peaks at the ends of the major axis (t = 0, T/2).
  EllipsePath e({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.3, 0.1, 1.0);
  const auto tt = knotTimes(e, 11, KnotPlacement::Time);
  const auto tc = knotTimes(e, 11, KnotPlacement::Curvature);
  EXPECT_DOUBLE_EQ(tc.front(), 0.0);
  EXPECT_DOUBLE_EQ(tc.back(), 1.0);
  for (std::size_t k = 1; k < tc.size(); ++k) EXPECT_GT(tc[k], tc[k - 1]);
  EXPECT_LT(tc[1] - tc[0], tt[1] - tt[0]);  // dense near the bend at t = 0
  EXPECT_GT(tc[3] - tc[2], tt[3] - tt[2]);  // sparse on the flat side around t = T/4
  std::vector<std::string> w;
  LinePath l({0, 0, 0}, {1, 0, 0}, 1.0);
  EXPECT_EQ(knotTimes(l, 5, KnotPlacement::Curvature, &w), knotTimes(l, 5, KnotPlacement::Time));
  ASSERT_EQ(w.size(), 1u);  // a line has no curvature: said, and time placement used
}

TEST(Knots, UnreachableKnotIsNamed) {
  const auto m = model::loadRobot("rv2f");
  LinePath l({0.1, 0.3, 0.3}, {0.6, 0.6, 0.6}, 1.0);  // the thesis line is beyond the RV-2F
  try {
    solveKnots(m, l, kDown, 11, KnotPlacement::Time, m.homeConfiguration());
    FAIL();
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("knot 5 of 11"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of reach of rv2f"), std::string::npos);
    // How far off, in units a person reads (not a bare residual mixing m and rad).
    EXPECT_EQ(std::string(e.what()).find("residual"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(" mm and "), std::string::npos) << e.what();
  }
}

TEST(Approximations, PassThroughTheKnotsWithTheirContinuity) {
  for (const auto& c : cases()) {
    const auto m = model::loadRobot(c.robot);
    for (KnotPlacement pl : {KnotPlacement::Time, KnotPlacement::Curvature}) {
      const Knots k = solveKnots(m, *c.path, kDown, c.knots, pl, m.homeConfiguration());
      for (std::size_t i = 0; i < k.q.size(); ++i)  // IK at the knots is exact
        EXPECT_LT((kinematics::toolPose(m, k.q[i]).p - k.x[i]).norm(), 1e-9);
      for (Method meth : allMethods()) {
        const auto tr = approximate(meth, k);
        const int n = m.dof();
        VectorXd q(n), qd(n), qdd(n), ql(n), qdl(n), qddl(n), qr(n), qdr(n), qddr(n);
        const std::string what = c.robot + " " + c.path->kind() + " " + methodName(meth);
        for (std::size_t i = 0; i < k.t.size(); ++i) {
          tr->evaluate(k.t[i], q, qd, qdd);
          EXPECT_LT((q - k.q[i]).cwiseAbs().maxCoeff(), 1e-9) << what << " knot " << i;
        }
        // Continuity at interior knots, from both sides.
        const double e = 1e-10;  // jerks reach 1e4 rad/s^3: keep e * jerk below the tolerances
        for (std::size_t i = 1; i + 1 < k.t.size(); ++i) {
          tr->evaluate(k.t[i] - e, ql, qdl, qddl);
          tr->evaluate(k.t[i] + e, qr, qdr, qddr);
          EXPECT_LT((ql - qr).cwiseAbs().maxCoeff(), 1e-5) << what;
          if (meth == Method::Bspline2) {
            // Consecutive control points are collinear: the direction is kept exactly (G1).
            const double cosang = qdl.dot(qdr) / std::max(1e-300, qdl.norm() * qdr.norm());
            const auto kinks = tr->kinks();
            const bool kinked = std::find(kinks.begin(), kinks.end(), static_cast<int>(i)) != kinks.end();
            EXPECT_LE(kinks.size(), 1u) << what;
            if (!kinked && qdl.norm() > 1e-6 && qdr.norm() > 1e-6) {
              EXPECT_GT(cosang, 1 - 1e-9) << what << " knot " << i;
            }
          } else {
            EXPECT_LT((qdl - qdr).cwiseAbs().maxCoeff(), 1e-4) << what << " knot " << i;  // C1
          }
          if (meth == Method::Spline3 || meth == Method::Spline5 || meth == Method::Ptp5) {
            EXPECT_LT((qddl - qddr).cwiseAbs().maxCoeff(), 1e-3 * std::max(1.0, qddl.cwiseAbs().maxCoeff())) << what;  // C2
          }
        }
        // Rest at both ends where the method says so.
        tr->evaluate(tr->startTime(), q, qd, qdd);
        const bool clamped = meth != Method::Spline5 && meth != Method::Bspline2;
        if (clamped) {
          EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12) << what;
        }
        tr->evaluate(tr->endTime(), q, qd, qdd);
        if (clamped) {
          EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12) << what;
        }
        // qd and qdd are the derivatives of q.
        for (double t : {0.123, 0.456, 0.789}) {
          const double h = 1e-6;
          tr->evaluate(t, q, qd, qdd);
          tr->evaluate(t + h, qr, qdr, qddr);
          tr->evaluate(t - h, ql, qdl, qddl);
          EXPECT_LT((qd - (qr - ql) / (2 * h)).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, qd.cwiseAbs().maxCoeff())) << what;
          EXPECT_LT((qdd - (qdr - qdl) / (2 * h)).cwiseAbs().maxCoeff(), 1e-4 * std::max(1.0, qdd.cwiseAbs().maxCoeff())) << what;
        }
      }
    }
  }
}

TEST(Approximations, QuadraticBezierUsesTheTangentIntersectionWhereTangentsMeet) {
  // Two joints: joint space is a plane and knot tangents meet; the middle control point is their
  // intersection, so the curve leaves and enters every knot along that knot's own tangent.
  Knots k;
  for (int i = 0; i < 7; ++i) {
    const double s = 0.4 * i;
    k.t.push_back(0.25 * i);
    k.q.push_back(Eigen::Vector2d(std::cos(s), std::sin(s)));
    k.qd.push_back(Eigen::Vector2d(-std::sin(s), std::cos(s)) * 1.6);
    k.qdd.push_back(Eigen::Vector2d::Zero());
    k.x.push_back(Eigen::Vector3d::Zero());
  }
  const auto tr = approximate(Method::Bspline2, k);
  EXPECT_TRUE(tr->kinks().empty());
  Eigen::Vector2d q, qdl, qdr, qdd;
  for (std::size_t i = 1; i + 1 < k.t.size(); ++i) {
    tr->evaluate(k.t[i] - 1e-12, q, qdl, qdd);
    tr->evaluate(k.t[i], q, qdr, qdd);
    EXPECT_NEAR(qdl.normalized().dot(k.qd[i].normalized()), 1.0, 1e-9) << "knot " << i;
    EXPECT_NEAR(qdr.normalized().dot(k.qd[i].normalized()), 1.0, 1e-9) << "knot " << i;
  }
}

TEST(Approximations, PtpSegmentsStopAtEveryKnotAndSplinesDoNot) {
  const auto m = model::loadRobot("irp6");
  const auto c = cases()[1];
  const Knots k = solveKnots(m, *c.path, kDown, c.knots, KnotPlacement::Time, m.homeConfiguration());
  VectorXd q(6), qd(6), qdd(6);
  approximate(Method::Ptp5, k)->evaluate(k.t[2], q, qd, qdd);
  EXPECT_LT(qd.norm(), 1e-10);
  EXPECT_LT(qdd.norm(), 1e-8);
  approximate(Method::Spline3, k)->evaluate(k.t[2], q, qd, qdd);
  EXPECT_GT(qd.norm(), 0.1);
  approximate(Method::Spline5, k)->evaluate(k.t[2], q, qd, qdd);
  EXPECT_LT((qd - k.qd[2]).norm(), 1e-9);  // the Jacobian's knot velocity
}

TEST(ErrorAnalysis, ErrorsVanishAtKnotsAndLimitsAreReported) {
  const auto m = model::loadRobot("irp6");
  const auto c = cases()[1];
  const Knots k = solveKnots(m, *c.path, kDown, c.knots, KnotPlacement::Time, m.homeConfiguration());
  const auto tr = approximate(Method::Spline3, k);
  const Sampled s = sampleAndCompare(m, *c.path, *tr, 501);  // 500 intervals: every knot is a sample
  ASSERT_EQ(s.t.size(), 501u);
  EXPECT_LT(s.error.front(), 1e-9);
  EXPECT_LT(s.error[100], 1e-9);  // t = 0.2 s, a knot
  EXPECT_GT(s.maxError, 1e-4);
  EXPECT_GE(s.maxError, s.rmsError);
  // A helix in one second is fast for the IRp-6's (estimated) limits: velocity limits are exceeded.
  bool velocity = false;
  for (const auto& v : s.violations) velocity |= v.kind == "velocity" && v.value > v.limit;
  EXPECT_TRUE(velocity);
}
