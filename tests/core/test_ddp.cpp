// SPDX-License-Identifier: Apache-2.0
// DDP / iLQR, the solver of the full-horizon MPC: on a linear-quadratic problem it is the
// finite-horizon LQR, checked against a Riccati recursion written in the test (controls,
// gains and cost to 1e-9); its finite-difference dynamics derivatives match the analytic ones
// of the test's systems; on a nonlinear pendulum swing it lowers the cost every accepted
// iteration and reaches the target; a shifted warm start converges in fewer iterations; it is
// deterministic and an iteration allocates nothing (the counter is shown to see allocations).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "CountingAllocator.hpp"
#include "nmpc/Ddp.hpp"

using namespace wb;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

/// x' = A x + B u, cost 1/2 sum (x'Qx + u'Ru) + 1/2 x_N' Qf x_N (all derivatives exact).
class LinearQuadratic : public nmpc::DdpProblem {
 public:
  LinearQuadratic(MatrixXd A_, MatrixXd B_, MatrixXd Q_, MatrixXd R_, MatrixXd Qf_)
      : A(std::move(A_)), B(std::move(B_)), Q(std::move(Q_)), R(std::move(R_)), Qf(std::move(Qf_)), qx(A.rows()), ru(B.cols()) {}
  int stateSize() const override { return static_cast<int>(A.rows()); }
  int controlSize() const override { return static_cast<int>(B.cols()); }
  void dynamics(int, const VectorXd& x, const VectorXd& u, VectorXd& next) noexcept override {
    next.noalias() = A * x;
    next.noalias() += B * u;
  }
  /// Exact (the finite-difference default is checked against these below).
  void dynamicsDerivatives(int, const VectorXd&, const VectorXd&, MatrixXd& fx, MatrixXd& fu) noexcept override {
    fx = A;
    fu = B;
  }
  double runningCost(int, const VectorXd& x, const VectorXd& u, VectorXd* lx, VectorXd* lu, MatrixXd* lxx, MatrixXd* luu,
                     MatrixXd* lux) noexcept override {
    if (lx) {
      lx->noalias() = Q * x;
      lu->noalias() = R * u;
      *lxx = Q;
      *luu = R;
      lux->setZero();
    }
    qx.noalias() = Q * x;
    ru.noalias() = R * u;
    return 0.5 * (x.dot(qx) + u.dot(ru));
  }
  double terminalCost(const VectorXd& x, VectorXd* lx, MatrixXd* lxx) noexcept override {
    if (lx) {
      lx->noalias() = Qf * x;
      *lxx = Qf;
    }
    qx.noalias() = Qf * x;
    return 0.5 * x.dot(qx);
  }
  MatrixXd A, B, Q, R, Qf;
  VectorXd qx, ru;  // scratch: the cost is evaluated without allocating
};

/// A damped pendulum, torque-driven, Euler-integrated: theta'' = -g/l sin(theta) - b theta' + u.
class Pendulum : public nmpc::DdpProblem {
 public:
  int stateSize() const override { return 2; }
  int controlSize() const override { return 1; }
  void dynamics(int, const VectorXd& x, const VectorXd& u, VectorXd& next) noexcept override {
    next[0] = x[0] + h * x[1];
    next[1] = x[1] + h * (-9.81 * std::sin(x[0]) - 0.1 * x[1] + u[0]);
  }
  double runningCost(int, const VectorXd&, const VectorXd& u, VectorXd* lx, VectorXd* lu, MatrixXd* lxx, MatrixXd* luu,
                     MatrixXd* lux) noexcept override {
    if (lx) {
      (*lx) << 0, 0;
      (*lu)[0] = r * u[0];
      lxx->setZero();
      (*luu)(0, 0) = r;
      lux->setZero();
    }
    return 0.5 * r * u[0] * u[0];
  }
  double terminalCost(const VectorXd& x, VectorXd* lx, MatrixXd* lxx) noexcept override {
    const double e0 = x[0] - M_PI, e1 = x[1];
    if (lx) {
      (*lx) << w * e0, w * e1;
      *lxx = w * MatrixXd::Identity(2, 2);
    }
    return 0.5 * w * (e0 * e0 + e1 * e1);
  }
  double h = 0.02, r = 1e-2, w = 1e3;
};

struct Lqr {
  std::vector<MatrixXd> K;
  double cost = 0;
  std::vector<VectorXd> u;
};

/// The finite-horizon discrete LQR by the backward Riccati recursion, then rolled out.
Lqr riccati(const LinearQuadratic& p, const VectorXd& x0, int N) {
  Lqr out;
  out.K.resize(static_cast<std::size_t>(N));
  MatrixXd P = p.Qf;
  for (int k = N - 1; k >= 0; --k) {
    const MatrixXd S = p.R + p.B.transpose() * P * p.B;
    const MatrixXd K = S.ldlt().solve(p.B.transpose() * P * p.A);
    P = p.Q + p.A.transpose() * P * (p.A - p.B * K);
    P = 0.5 * (P + P.transpose()).eval();
    out.K[static_cast<std::size_t>(k)] = K;
  }
  VectorXd x = x0;
  for (int k = 0; k < N; ++k) {
    const VectorXd u = -out.K[static_cast<std::size_t>(k)] * x;
    out.cost += 0.5 * (x.dot(p.Q * x) + u.dot(p.R * u));
    out.u.push_back(u);
    x = p.A * x + p.B * u;
  }
  out.cost += 0.5 * x.dot(p.Qf * x);
  return out;
}

LinearQuadratic randomLq(std::mt19937& rng, int nx, int nu) {
  std::normal_distribution<double> g(0, 1);
  auto rnd = [&](int r, int c) {
    MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = g(rng);
    return M;
  };
  const MatrixXd A = MatrixXd::Identity(nx, nx) + 0.1 * rnd(nx, nx);
  const MatrixXd B = 0.1 * rnd(nx, nu);
  const MatrixXd Lq = rnd(nx, nx), Lr = rnd(nu, nu);
  return LinearQuadratic(A, B, Lq * Lq.transpose() + 0.1 * MatrixXd::Identity(nx, nx),
                         Lr * Lr.transpose() + 0.1 * MatrixXd::Identity(nu, nu), 10 * MatrixXd::Identity(nx, nx));
}

TEST(Ddp, OnALinearQuadraticProblemItIsTheRiccatiSolution) {
  std::mt19937 rng(24);
  for (int trial = 0; trial < 10; ++trial) {
    const int nx = 2 + trial % 5, nu = 1 + trial % 3, N = 20 + 5 * (trial % 3);
    SCOPED_TRACE(trial);
    LinearQuadratic p = randomLq(rng, nx, nu);
    VectorXd x0 = VectorXd::Random(nx);
    const Lqr lqr = riccati(p, x0, N);
    nmpc::DdpSettings s;
    s.regularisation = 0;  // the exact Newton step: one iteration is the optimum
    nmpc::Ddp ddp(nx, nu, N, s);
    const nmpc::DdpResult r = ddp.solve(p, x0);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.iterations, 2) << "one step, then the model sees no decrease";
    EXPECT_DOUBLE_EQ(r.lastStep, 1.0);
    EXPECT_NEAR(r.cost, lqr.cost, 1e-9 * std::max(1.0, lqr.cost));
    double uScale = 1, kScale = 1;  // relative to the solution's size (the random systems differ a lot)
    for (int k = 0; k < N; ++k) {
      uScale = std::max(uScale, lqr.u[static_cast<std::size_t>(k)].cwiseAbs().maxCoeff());
      kScale = std::max(kScale, lqr.K[static_cast<std::size_t>(k)].cwiseAbs().maxCoeff());
    }
    for (int k = 0; k < N; ++k) {
      EXPECT_LT((ddp.control(k) - lqr.u[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(), 1e-9 * uScale) << k;
      EXPECT_LT((ddp.gain(k) + lqr.K[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(), 1e-9 * kScale) << k;
    }
    // The default solver (mu = 1e-6 on Q_uu) stops once its model sees no decrease worth a
    // step: within about mu of the optimum, relative.
    nmpc::Ddp reg(nx, nu, N);
    reg.solve(p, x0);
    for (int k = 0; k < N; ++k)
      EXPECT_LT((reg.control(k) - lqr.u[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(),
                1e-4 * std::max(1.0, lqr.u[static_cast<std::size_t>(k)].cwiseAbs().maxCoeff()));
  }
}

TEST(Ddp, FiniteDifferenceDerivativesMatchTheAnalyticOnes) {
  std::mt19937 rng(5);
  LinearQuadratic p = randomLq(rng, 4, 2);
  MatrixXd fx(4, 4), fu(4, 2);
  nmpc::Ddp ddp(4, 2, 3);
  ddp.solve(p, VectorXd::Zero(4));  // sizes the problem's scratch
  p.nmpc::DdpProblem::dynamicsDerivatives(0, VectorXd::Random(4), VectorXd::Random(2), fx, fu);  // the default
  EXPECT_LT((fx - p.A).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((fu - p.B).cwiseAbs().maxCoeff(), 1e-8);
  // The pendulum's: d next[1] / d theta = -h g cos(theta).
  Pendulum pen;
  MatrixXd px(2, 2), pu(2, 1);
  nmpc::Ddp d2(2, 1, 3);
  d2.solve(pen, VectorXd::Zero(2));
  VectorXd x(2);
  x << 0.7, -0.3;
  pen.dynamicsDerivatives(0, x, VectorXd::Constant(1, 0.2), px, pu);
  EXPECT_NEAR(px(1, 0), -pen.h * 9.81 * std::cos(0.7), 1e-8);
  EXPECT_NEAR(px(1, 1), 1 - pen.h * 0.1, 1e-8);
  EXPECT_NEAR(pu(1, 0), pen.h, 1e-8);
}

TEST(Ddp, SwingsThePendulumUpAndAWarmStartIsCheaper) {
  Pendulum p;
  const int N = 150;  // 3 s
  nmpc::DdpSettings s;
  s.maxIterations = 200;
  nmpc::Ddp ddp(2, 1, N, s);
  const VectorXd x0 = VectorXd::Zero(2);
  const nmpc::DdpResult r = ddp.solve(p, x0);
  EXPECT_TRUE(r.converged) << r.iterations;
  EXPECT_LT(std::abs(ddp.state(N)[0] - M_PI), 0.02) << "upright at the end";
  EXPECT_LT(std::abs(ddp.state(N)[1]), 0.1);
  // Deterministic.
  nmpc::Ddp again(2, 1, N, s);
  again.solve(p, x0);
  for (int k = 0; k < N; ++k) EXPECT_EQ(again.control(k)[0], ddp.control(k)[0]);
  // The next cycle: one step later, the plan shifted; fewer iterations than from scratch.
  VectorXd x1(2);
  p.dynamics(0, x0, ddp.control(0), x1);
  ddp.shift();
  const nmpc::DdpResult warm = ddp.solve(p, x1);
  EXPECT_TRUE(warm.converged);
  EXPECT_LT(warm.iterations * 2, r.iterations) << warm.iterations << " vs " << r.iterations;
  EXPECT_LT(std::abs(ddp.state(N)[0] - M_PI), 0.02);
}

TEST(Ddp, AnIterationAllocatesNothing) {
  ASSERT_TRUE(test::counterCounts());
  std::mt19937 rng(9);
  LinearQuadratic p = randomLq(rng, 6, 3);
  nmpc::DdpSettings s;
  s.maxIterations = 5;
  nmpc::Ddp ddp(6, 3, 30, s);
  VectorXd x0 = VectorXd::Random(6);
  ddp.solve(p, x0);  // sizes the problem's scratch
  Pendulum pen;
  nmpc::Ddp d2(2, 1, 40, s);
  const VectorXd down = VectorXd::Zero(2);
  d2.solve(pen, down);
  {
    test::AllocationCheck check;
    for (int c = 0; c < 10; ++c) {
      ddp.shift();
      x0 *= 0.9;
      ddp.solve(p, x0);
      d2.shift();
      d2.solve(pen, down);
    }
    EXPECT_EQ(check.count(), 0);
  }
}

}  // namespace

namespace {
TEST(Ddp, ANonConvexOrMismatchedProblemEndsWithoutHanging) {
  std::mt19937 rng(3);
  LinearQuadratic p = randomLq(rng, 3, 2);
  p.R = -p.R;  // Q_uu not positive anywhere near: the regularisation must grow from 0
  nmpc::DdpSettings s;
  s.regularisation = 0;
  nmpc::Ddp ddp(3, 2, 10, s);
  const nmpc::DdpResult r = ddp.solve(p, VectorXd::Ones(3));
  EXPECT_LE(r.iterations, s.maxIterations);
  EXPECT_TRUE(std::isfinite(r.cost));
  // A problem of other sizes is not solved.
  nmpc::Ddp other(4, 2, 10);
  const nmpc::DdpResult m = other.solve(p, VectorXd::Ones(4));
  EXPECT_EQ(m.iterations, 0);
  EXPECT_FALSE(m.converged);
}
}  // namespace

namespace {
TEST(Ddp, ShiftByInterpolatesInPlaceAndHoldsTheLast) {
  nmpc::Ddp ddp(1, 1, 5);
  std::vector<VectorXd> us;
  for (int k = 0; k < 5; ++k) us.push_back(VectorXd::Constant(1, 10.0 * k));  // 0 10 20 30 40
  ddp.setControls(us);
  ddp.shiftBy(0.25);
  EXPECT_DOUBLE_EQ(ddp.control(0)[0], 2.5);
  EXPECT_DOUBLE_EQ(ddp.control(3)[0], 32.5);
  EXPECT_DOUBLE_EQ(ddp.control(4)[0], 40.0) << "beyond the plan: the last decision held";
  ddp.setControls(us);
  ddp.shiftBy(2.0);  // a whole number: the plain shift
  EXPECT_DOUBLE_EQ(ddp.control(0)[0], 20.0);
  EXPECT_DOUBLE_EQ(ddp.control(2)[0], 40.0);
  EXPECT_DOUBLE_EQ(ddp.control(4)[0], 40.0);
  ddp.setControls(us);
  ddp.shiftBy(-1.0);  // time going backwards changes nothing
  EXPECT_DOUBLE_EQ(ddp.control(1)[0], 10.0);
}

TEST(Ddp, AnExpiredDeadlineStillGetsOneIteration) {
  std::mt19937 rng(5);
  LinearQuadratic p = randomLq(rng, 3, 2);
  nmpc::Ddp ddp(3, 2, 10);
  const nmpc::DdpResult cold = ddp.solve(p, VectorXd::Ones(3), [] { return false; });
  nmpc::Ddp late(3, 2, 10);
  const nmpc::DdpResult r = late.solve(p, VectorXd::Ones(3), [] { return true; });
  EXPECT_EQ(r.iterations, 1) << "one iteration whatever the budget";
  EXPECT_TRUE(r.stoppedByDeadline);
  EXPECT_TRUE(cold.converged) << "without a deadline it goes on to its convergence test";
  EXPECT_FALSE(r.converged);
  // On a linear-quadratic problem the first full step is already the optimum.
  EXPECT_NEAR(r.cost, cold.cost, 1e-9 * std::max(1.0, std::abs(cold.cost)));
}
}  // namespace
