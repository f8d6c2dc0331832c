// SPDX-License-Identifier: Apache-2.0
// Identification against systems generated here with known coefficients (fixed seeds):
// ARX, ARMAX, OE and Box-Jenkins recovered within stated tolerances as the data grows, fit %
// near the noise bound, the order scan's choice, residual tests that tell a right structure
// from a wrong one, the neural model beating ARX on a nonlinear system, models and weights
// through JSON, CSV files with bad content named, and a simulated RV-2F axis identified.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "ident/Dataset.hpp"
#include "ident/Estimation.hpp"
#include "ident/Excitation.hpp"
#include "ident/NeuralModel.hpp"
#include "ident/Polynomial.hpp"
#include "ident/Validation.hpp"
#include "link/ControllerEmulator.hpp"
#include "model/RobotLoader.hpp"

using namespace wb::ident;
using Eigen::VectorXd;

namespace {
VectorXd v(std::initializer_list<double> x) {
  VectorXd r(static_cast<Eigen::Index>(x.size()));
  Eigen::Index i = 0;
  for (double d : x) r[i++] = d;
  return r;
}

/// A PRBS-like input: +-1 held for a random 1..8 samples.
VectorXd input(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> hold(1, 8);
  VectorXd u(n);
  double level = 1;
  for (Eigen::Index k = 0; k < n;) {
    const int h = hold(rng);
    for (int i = 0; i < h && k < n; ++i) u[k++] = level;
    level = -level;
  }
  return u;
}
VectorXd noise(Eigen::Index n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  VectorXd e(n);
  for (Eigen::Index k = 0; k < n; ++k) e[k] = g(rng);
  return e;
}

/// y = B/(A F) u + C/(A D) e.
IdData generate(const PolyModel& truth, Eigen::Index n, double sigma, unsigned seed) {
  const VectorXd u = input(n, seed), e = noise(n, sigma, seed + 100);
  const VectorXd y = filter(truth.B, polyMul(truth.A, truth.F), u) + filter(truth.C, polyMul(truth.A, truth.D), e);
  return {u, y, 0.01};
}

PolyModel truthModel(Structure s) {
  PolyModel m;
  m.structure = s;
  m.nk = 1;
  m.dt = 0.01;
  m.B = v({0, 1.0, 0.5});
  switch (s) {
    case Structure::Arx: m.A = v({1, -1.5, 0.7}); break;
    case Structure::Armax:
      m.A = v({1, -1.5, 0.7});
      m.C = v({1, 0.5});
      break;
    case Structure::Oe: m.F = v({1, -1.2, 0.5}); break;
    case Structure::Bj:
      m.F = v({1, -1.2, 0.5});
      m.C = v({1, 0.4});
      m.D = v({1, -0.7});
      break;
  }
  return m;
}

double coefError(const PolyModel& a, const PolyModel& b) {
  double e = 0;
  e = std::max(e, (a.A - b.A).cwiseAbs().maxCoeff());
  e = std::max(e, (a.B - b.B).cwiseAbs().maxCoeff());
  if (a.C.size() == b.C.size()) e = std::max(e, (a.C - b.C).cwiseAbs().maxCoeff());
  if (a.D.size() == b.D.size()) e = std::max(e, (a.D - b.D).cwiseAbs().maxCoeff());
  if (a.F.size() == b.F.size()) e = std::max(e, (a.F - b.F).cwiseAbs().maxCoeff());
  return e;
}

Orders ordersOf(const PolyModel& m) { return m.orders(); }
}  // namespace

TEST(Polynomial, FilterRootsAndStabilisation) {
  const VectorXd x = noise(50, 1.0, 3);
  const VectorXd y = filter(v({0.5, 0.2}), v({1, -0.9}), x);
  double prev = 0;
  for (int t = 0; t < 50; ++t) {
    const double want = 0.9 * prev + 0.5 * x[t] + (t > 0 ? 0.2 * x[t - 1] : 0.0);
    EXPECT_NEAR(y[t], want, 1e-12);
    prev = y[t];
  }
  const VectorXd p = polyMul(v({1, -0.5}), v({1, -1.5}));
  auto r = roots(p);
  std::sort(r.begin(), r.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  EXPECT_NEAR(r[0].real(), 0.5, 1e-12);
  EXPECT_NEAR(r[1].real(), 1.5, 1e-12);
  EXPECT_FALSE(isStable(p));
  const VectorXd s = stabilise(p);
  EXPECT_TRUE(isStable(s));
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  auto rs = roots(s);
  std::sort(rs.begin(), rs.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  EXPECT_NEAR(rs[0].real(), 0.5, 1e-9);
  EXPECT_NEAR(rs[1].real(), 1 / 1.5, 1e-9) << "reflected to 1 / conj";
}

TEST(Arx, CoefficientsConvergeAsDataGrows) {
  const PolyModel truth = truthModel(Structure::Arx);
  double last = 1e9;
  for (Eigen::Index n : {500, 4000, 32000}) {
    const PolyModel m = fitArx(generate(truth, n, 0.1, 5), 2, 2, 1);
    const double err = coefError(m, truth);
    std::printf("ARX N = %6ld: max coefficient error %.4f\n", static_cast<long>(n), err);
    EXPECT_LT(err, last * 1.2) << n;
    last = err;
  }
  EXPECT_LT(last, 0.01);
}

TEST(Pem, ArmaxOeAndBoxJenkinsRecoverTheirSystems) {
  for (Structure s : {Structure::Armax, Structure::Oe, Structure::Bj}) {
    const PolyModel truth = truthModel(s);
    const IdData d = generate(truth, 8000, 0.2, 11);
    PemReport rep;
    const PolyModel m = fitPem(d, s, ordersOf(truth), {}, &rep);
    const double err = coefError(m, truth);
    std::printf("%s: max coefficient error %.4f after %d iterations, loss %.5f (noise variance 0.04)\n", structureName(s), err,
                rep.iterations, rep.finalLoss);
    EXPECT_LT(err, s == Structure::Bj ? 0.08 : 0.05) << structureName(s);
    EXPECT_TRUE(isStable(m.C) && isStable(m.D) && isStable(m.F));
    EXPECT_LE(rep.finalLoss, rep.initialLoss);
    EXPECT_NEAR(rep.finalLoss, 0.04, 0.006) << "the one-step residual is the white noise";
  }
}

TEST(Pem, ArxIsBiasedOnOutputErrorDataWhereOeIsNot) {
  const PolyModel truth = truthModel(Structure::Oe);
  const IdData d = generate(truth, 8000, 0.3, 21);
  const PolyModel arx = fitArx(d, 2, 2, 1);
  PolyModel asOe = arx;
  asOe.F = arx.A;
  asOe.A = VectorXd::Ones(1);
  const PolyModel oe = fitPem(d, Structure::Oe, ordersOf(truth));
  EXPECT_GT(coefError(asOe, truth), 3 * coefError(oe, truth));
}

TEST(Validation, FitNearTheNoiseBoundAndResidualTestsTellTheStructure) {
  const PolyModel truth = truthModel(Structure::Armax);
  const IdData train = generate(truth, 6000, 0.2, 31), check = generate(truth, 6000, 0.2, 41);
  const PolyModel armax = fitPem(train, Structure::Armax, ordersOf(truth));
  const Validation good = validate(armax, check.u, check.y);
  // The best any model can do: the true one on the same data.
  const Validation bound = validate(truth, check.u, check.y);
  std::printf("ARMAX on validation data: fit %.2f %% (truth %.2f %%), one-step %.2f %%, residual autocorrelation outside %.2f\n",
              good.fitPercent, bound.fitPercent, good.oneStepFitPercent, good.correlations.autoOutside());
  EXPECT_NEAR(good.fitPercent, bound.fitPercent, 0.5);
  EXPECT_GT(good.oneStepFitPercent, good.fitPercent);
  EXPECT_LT(good.correlations.autoOutside(), 0.1);
  EXPECT_LT(good.correlations.crossOutside(), 0.1);
  const PolyModel wrong = fitArx(train, 1, 1, 1);  // too simple: coloured residuals
  const Validation bad = validate(wrong, check.u, check.y);
  EXPECT_GT(bad.correlations.autoOutside(), 0.3);
  EXPECT_LT(bad.fitPercent, good.fitPercent);
}

TEST(Arx, OrderScanPicksTheTrueOrders) {
  const IdData d = generate(truthModel(Structure::Arx), 4000, 0.1, 51);
  const auto rows = arxOrderScan(d, 1, 4, 1, 4, 1);
  ASSERT_EQ(rows.size(), 16u);
  EXPECT_EQ(rows[0].na, 2);
  EXPECT_EQ(rows[0].nb, 2);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GE(rows[i].aic, rows[0].aic);
  EXPECT_THROW(fitArx(d, -1, 2, 1), std::invalid_argument);
  EXPECT_THROW(fitArx({d.u.head(5), d.y.head(5), 0.01}, 2, 2, 1), std::invalid_argument);
}

TEST(Neural, BeatsArxOnANonlinearSystemAndRoundTripsThroughJson) {
  // A Hammerstein axis: a saturating actuator before linear dynamics.
  auto make = [](unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> lvl(-1, 1);
    std::uniform_int_distribution<int> hold(5, 40);
    const Eigen::Index n = 3000;
    VectorXd u(n), y = VectorXd::Zero(n);
    for (Eigen::Index k = 0; k < n;) {
      const double l = lvl(rng);
      for (int i = hold(rng); i > 0 && k < n; --i) u[k++] = l;
    }
    const VectorXd e = noise(n, 0.002, seed + 7);
    for (Eigen::Index t = 2; t < n; ++t) y[t] = 1.5 * y[t - 1] - 0.6 * y[t - 2] + 0.1 * std::tanh(3 * u[t - 1]) + e[t];
    return IdData{u, y, 0.01};
  };
  const IdData train = make(61), check = make(71);
  NeuralOptions o;
  o.epochs = 120;
  o.patience = 20;
  const NeuralModel nn = trainNeural(train, nullptr, o);
  ASSERT_FALSE(nn.trainLoss.empty());
  EXPECT_LT(nn.trainLoss.back(), nn.trainLoss.front()) << "the loss falls over the epochs";
  const double nnFit = fitPercent(check.y, nn.simulate(check.u, check.y));
  const PolyModel arx = fitArx(train, 2, 2, 1);
  const double arxFit = fitPercent(check.y, arx.simulate(check.u, check.y));
  std::printf("nonlinear axis, validation: neural fit %.1f %%, ARX(2,2) fit %.1f %% (best epoch %d)\n", nnFit, arxFit,
              nn.bestEpoch);
  EXPECT_GT(nnFit, arxFit + 5);
  const NeuralModel back = neuralModelFromJson(toJson(nn));
  EXPECT_NEAR((back.predict(check.u, check.y) - nn.predict(check.u, check.y)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  nlohmann::json broken = toJson(nn);
  broken["sizes"] = {3, 1};
  EXPECT_THROW(neuralModelFromJson(broken), std::runtime_error);
}

TEST(PolyModel, JsonRoundTripAndMalformedFields) {
  PolyModel m = truthModel(Structure::Bj);
  m.u0 = 0.3;
  m.y0 = -0.1;
  const PolyModel back = polyModelFromJson(toJson(m));
  EXPECT_EQ(back.structure, Structure::Bj);
  EXPECT_EQ(coefError(back, m), 0.0);
  EXPECT_EQ(back.u0, 0.3);
  nlohmann::json j = toJson(m);
  j["C"] = {2.0, 0.4};
  try {
    polyModelFromJson(j);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'C' must start with 1"), std::string::npos) << e.what();
  }
  j = toJson(m);
  j["type"] = "narmax";
  EXPECT_THROW(polyModelFromJson(j), std::runtime_error);
}

TEST(Dataset, CsvProblemsAreNamedByFileLineAndColumn) {
  const auto dir = std::filesystem::temp_directory_path() / ("wb_ident_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const char* name, const std::string& text) {
    const std::string p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  };
  std::string good = "t_s,u,y\n";
  for (int k = 0; k < 20; ++k)
    good += std::to_string(0.01 * k) + "," + std::to_string(k % 2) + "," + std::to_string(0.1 * k) + "\n";
  const auto ok = loadCsv(write("good.csv", good), "t_s", "u", "y");
  EXPECT_EQ(ok.data.y.size(), 20);
  EXPECT_NEAR(ok.data.dt, 0.01, 1e-12);
  EXPECT_TRUE(ok.warnings.empty());
  const auto byIndex = loadCsv(write("good2.csv", good), "0", "1", "2");
  EXPECT_EQ(byIndex.data.u[1], 1.0);

  struct Case {
    const char* name;
    std::string text;
    const char* expect;
  };
  std::string missing = good;
  missing.replace(missing.find("\n0.050000,1,"), 11, "\n0.050000,,");
  std::string back = "t_s,u,y\n0,0,0\n0.01,1,1\n0.005,1,1\n";
  for (int k = 3; k < 20; ++k) back += std::to_string(0.01 * k) + ",0,0\n";
  for (const Case& c : {Case{"missing.csv", missing, "missing.csv:7: column 'u' has no value"},
                        Case{"back.csv", back, "back.csv:4: column 't_s': time 0.005 is not after 0.01"},
                        Case{"text.csv", "t_s,u,y\n0,a,1\n", "text.csv:2: column 'u': 'a' is not a finite number"}}) {
    try {
      loadCsv(write(c.name, c.text), "t_s", "u", "y");
      FAIL() << c.name;
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  try {
    loadCsv(write("cols.csv", good), "t_s", "torque", "y");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'torque' (columns: t_s, u, y)"), std::string::npos) << e.what();
  }
  // Jittered time stamps: resampled with a warning.
  std::string jitter = "t_s,u,y\n";
  for (int k = 0; k < 40; ++k)
    jitter += std::to_string(0.01 * k + (k % 3 == 1 ? 0.002 : 0.0)) + "," + std::to_string(k) + "," + std::to_string(2 * k) +
              "\n";
  const auto rs = loadCsv(write("jitter.csv", jitter), "t_s", "u", "y");
  ASSERT_EQ(rs.warnings.size(), 1u);
  EXPECT_NE(rs.warnings[0].find("resampled"), std::string::npos);
  for (Eigen::Index i = 0; i < rs.data.y.size(); ++i)
    EXPECT_NEAR(rs.data.y[i], 2 * rs.data.u[i], 1e-9) << "linear data stays linear";
  std::filesystem::remove_all(dir);
}

namespace {
/// The PRBS the identification of a simulated axis starts from: 0.1 rad, 50 ms bits.
ExcitationOptions prbs(double duration) {
  ExcitationOptions o;
  o.signal = Signal::Prbs;
  o.amplitude = 0.1;
  o.bitTime = 0.05;
  o.duration = duration;
  return o;
}
}  // namespace

TEST(Excitation, EveryStructureIdentifiesASimulatedRv2fAxis) {
  const auto m = wb::model::loadRobot("rv2f");
  ExcitationOptions o = prbs(8);
  const ExcitationRun train = runExcitation(m, 2, o, 3.5e-3);
  o.signal = Signal::Square;
  o.amplitude = 0.15;
  o.period = 1.0;
  o.duration = 4;
  const ExcitationRun check = runExcitation(m, 2, o, 3.5e-3);
  double u0 = 0, y0 = 0;
  const IdData d = detrend(train.data(), Detrend::Mean, &u0, &y0);
  IdData v = check.data();
  v.u.array() -= u0;
  v.y.array() -= y0;
  Orders ord;
  ord.na = 2;
  ord.nb = 2;
  ord.nc = 1;
  ord.nd = 1;
  ord.nf = 2;
  ord.nk = 1;
  for (Structure s : {Structure::Arx, Structure::Armax, Structure::Oe, Structure::Bj}) {
    const PolyModel pm = fitModel(d, s, ord);
    const double fit = fitPercent(v.y, pm.simulate(v.u, v.y));
    std::printf("RV-2F axis 2, %s: train fit %.2f %%, validation fit %.2f %%, gain %.3f\n", structureName(s), pm.fitPercent, fit,
                pm.gain());
    EXPECT_GT(fit, 90.0) << structureName(s);
    EXPECT_NEAR(pm.gain(), 1.0, 0.05) << "a position servo follows its target";
  }
  EXPECT_THROW(runExcitation(m, 7, o, 3.5e-3), std::invalid_argument);
}

TEST(Excitation, AnIdentifiedModelDrivesTheSimulatedAxis) {
  const auto m = wb::model::loadRobot("rv2f");
  const ExcitationRun train = runExcitation(m, 3, prbs(6), 3.5e-3);
  double u0 = 0, y0 = 0;
  const IdData d = detrend(train.data(), Detrend::Mean, &u0, &y0);
  Orders ord;
  ord.nb = 2;
  ord.nf = 2;
  PolyModel pm = fitPem(d, Structure::Oe, ord);
  pm.u0 = u0;
  pm.y0 = y0;
  // A model 20 % faster than the arm (its poles moved), so the axis visibly follows it.
  pm.F = polyMul(v({1, -0.8}), v({1, -0.8}));
  pm.B = v({0, 0.02, 0.02});
  wb::link::ControllerEmulator emu(m, 3.5e-3);
  std::string error;
  ASSERT_TRUE(emu.setAxisResponse(toAxisResponse(pm, 2, "test"), error)) << error;
  EXPECT_EQ(emu.identifiedAxes(), 1);
  const Eigen::VectorXd q0 = m.readyPose();
  emu.reset(q0);
  ExcitationOptions sq;  // smooth enough for the controller's per-cycle step
  sq.signal = Signal::Chirp;
  sq.amplitude = 0.05;
  sq.f0 = 0.5;
  sq.f1 = 3;
  sq.duration = 1.4;
  const VectorXd s = excitationSignal(sq, 3.5e-3, 400);
  VectorXd u(400), y(400);
  wb::link::Joints target{};
  for (int k = 0; k < 400; ++k) {
    for (int i = 0; i < m.dof(); ++i) target[static_cast<std::size_t>(i)] = q0[i];
    target[2] = q0[2] + s[k];
    ASSERT_EQ(emu.setTarget(target), wb::link::kTargetAccepted);
    emu.advance();
    u[k] = target[2];
    y[k] = emu.q()[2];
  }
  // The model from the same start: y0 + B/F (u - u0), started at rest at q0.
  VectorXd expect(400);
  wb::link::AxisFilter f;
  f.configure(toAxisResponse(pm, 2));
  f.reset(q0[2]);
  for (int k = 0; k < 400; ++k) expect[k] = f.step(u[k]);
  EXPECT_LT((y - expect).cwiseAbs().maxCoeff(), 1e-12) << "the axis is the model";
  EXPECT_GT((y - u).cwiseAbs().maxCoeff(), 0.01) << "and it lags its target as the model says";

  PolyModel other = pm;
  other.dt = 7.11e-3;
  EXPECT_FALSE(emu.setAxisResponse(toAxisResponse(other, 2), error));
  EXPECT_NE(error.find("sampled at 7.110000 ms, the link runs at 3.500000 ms"), std::string::npos) << error;
}

#include "ident/PhysicalIdentification.hpp"

TEST(Physical, BaseParametersOfTheRobotFileAreRecovered) {
  for (const char* robot : {"puma560", "rv2f", "twolink"}) {
    const auto m = wb::model::loadRobot(robot);
    PhysicalOptions o;
    o.duration = 10;
    const PhysicalResult exact = identifyPhysical(m, o);
    EXPECT_LT(exact.baseParameters, exact.parameters) << "not every parameter acts on the torques";
    EXPECT_LT(exact.largestRelativeError, 1e-6) << robot;
    EXPECT_LT(exact.validationErrorRms, 1e-8 * std::max(1.0, exact.validationTorqueRms)) << robot;
    o.torqueNoise = 0.05;  // N m
    const PhysicalResult noisy = identifyPhysical(m, o);
    std::printf(
        "%s: %d of %d parameters identifiable, condition %.0f; with 0.05 N m noise: validation torque error %.4f of RMS %.3f N m, "
        "largest base-parameter error %.1f %%\n",
        robot, noisy.baseParameters, noisy.parameters, noisy.conditionNumber, noisy.validationErrorRms, noisy.validationTorqueRms,
        100 * noisy.largestRelativeError);
    EXPECT_LT(noisy.validationErrorRms, 0.05) << robot << ": torques predicted within the noise";
  }
  const auto puma = wb::model::loadRobot("puma560");
  PhysicalOptions withFriction;
  withFriction.actuation = true;
  withFriction.duration = 10;
  const PhysicalResult a = identifyPhysical(puma, withFriction);
  EXPECT_GT(a.parameters, 60);
  EXPECT_LT(a.largestRelativeError, 1e-5) << "armature and friction too";
}
