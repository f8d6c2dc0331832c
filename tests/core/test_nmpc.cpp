// The thesis-mode NMPC: golden section and Powell as appendix D sets them, the penalty, and
// the obstacle experiment's physical claims (never inside an obstacle, back on the path).
#include <gtest/gtest.h>

#include "nmpc/ObstacleExperiment.hpp"
#include "nmpc/Penalty.hpp"
#include "nmpc/Powell.hpp"

using namespace wb;

TEST(GoldenSection, FindsTheMinimumToTheWidth) {
  int evals = 0;
  const double x = nmpc::goldenSection(-0.05, 0.05, 0.01, [](double a) { return (a - 0.0213) * (a - 0.0213); }, &evals);
  EXPECT_NEAR(x, 0.0213, 0.005);
  EXPECT_EQ(evals, 2 + 5) << "0.1 shrinks below 0.01 in 5 golden steps";
  EXPECT_NEAR(nmpc::goldenSection(-0.05, 0.05, 0.01, [](double a) { return -a; }), 0.05, 0.01) << "edge minimum";
}

namespace {
struct Bowl final : nmpc::Objective {
  Eigen::MatrixXd A;
  Eigen::VectorXd c;
  int calls = 0;
  double operator()(const Eigen::VectorXd& x) noexcept override {
    ++calls;
    return (x - c).dot(A * (x - c));
  }
};
}  // namespace

TEST(Powell, ConjugateDirectionsMinimiseACoupledBowl) {
  Bowl f;
  f.A = Eigen::MatrixXd::Identity(3, 3);
  f.A(0, 1) = f.A(1, 0) = 0.6;
  f.c = Eigen::Vector3d(0.07, -0.05, 0.03);
  nmpc::PowellSettings s;
  s.maxIterations = 20;
  s.stepTolerance = 1e-4;
  s.lineTolerance = 1e-4;
  nmpc::Powell p(3, s);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  const auto r = p.minimize(f, x);
  EXPECT_LT((x - f.c).norm(), 2e-3);
  EXPECT_FALSE(r.stoppedByDeadline);
  EXPECT_EQ(r.evaluations, f.calls);
  // Anytime: an expired budget returns at once with the start point.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(3);
  const auto cut = p.minimize(f, y, [] { return true; });
  EXPECT_TRUE(cut.stoppedByDeadline);
  EXPECT_EQ(y, Eigen::VectorXd::Zero(3));
}

TEST(Penalty, HasAppendixDsTerms) {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(6), start = p, end = p;
  end[0] = 0.5;
  EXPECT_NEAR(nmpc::penalty(p, start, end, {}), 8 * 0.25, 1e-12);
  start[1] = 1.0;
  EXPECT_NEAR(nmpc::penalty(p, start, end, {}), 8 * 0.25 + 10 * std::pow(0.03, 4), 1e-12);
  nmpc::JointBox b{Eigen::VectorXd::Zero(6), Eigen::VectorXd::Constant(6, 0.2)};
  const double inside = nmpc::penalty(p, p, p, {b});
  EXPECT_NEAR(inside, 0.005 * std::pow(2 * std::atan(2.0), 6), 1e-12);
  EXPECT_TRUE(b.contains(p));
  Eigen::VectorXd out = p;
  out[3] = 0.5;
  EXPECT_FALSE(b.contains(out));
  EXPECT_NEAR(b.distance(out), 0.3, 1e-12);
  EXPECT_LT(nmpc::penalty(out, out, out, {b}), 0.2 * inside);
}

TEST(NmpcObstacles, PassesBothObstaclesWithoutEnteringAndReturnsToThePath) {
  const auto r = nmpc::runObstacleExperiment();
  ASSERT_FALSE(r.stopped);
  ASSERT_EQ(r.minDistance.size(), 2u);
  EXPECT_GT(r.minDistance[0], 0) << "never inside obstacle 1";
  EXPECT_GT(r.minDistance[1], 0) << "never inside obstacle 2";
  EXPECT_GT(r.maxDeviation, 0.05) << "it goes round them";
  EXPECT_LT(r.finalError, 0.05) << "and ends at the goal";
  const auto again = nmpc::runObstacleExperiment();
  ASSERT_EQ(again.samples.size(), r.samples.size());
  EXPECT_EQ(again.samples.back().q, r.samples.back().q) << "deterministic in virtual time";
}
