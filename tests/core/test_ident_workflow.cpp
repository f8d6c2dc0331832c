// SPDX-License-Identifier: Apache-2.0
// The identification workflow the panel and the CLI share: data prepared with the training's
// operating point applied to the validation data, one sample time enforced, every structure
// fitted and evaluated, models saved with their operating point, and the refusals named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "ident/Polynomial.hpp"
#include "ident/Workflow.hpp"
#include "model/RobotLoader.hpp"

using namespace wb::ident;
using Eigen::VectorXd;

namespace {

/// y = 0.9 y(t-1) + 0.1 u(t-1) about an operating point (u0, y0), u a random square wave.
LoadedData firstOrder(Eigen::Index n, double dt, double u0, double y0, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> hold(3, 15);
  LoadedData d;
  d.data.dt = dt;
  d.data.u.resize(n);
  d.data.y.resize(n);
  double level = 1, y = 0, uPrev = 0;
  for (Eigen::Index k = 0; k < n;) {
    const int h = hold(rng);
    for (int i = 0; i < h && k < n; ++i, ++k) {
      y = 0.9 * y + 0.1 * uPrev;
      uPrev = level;
      d.data.u[k] = u0 + level;
      d.data.y[k] = y0 + y;
      d.t.push_back(static_cast<double>(k) * dt);
    }
    level = -level;
  }
  return d;
}

}  // namespace

TEST(IdentWorkflow, SplitKeepsTimesAndShiftsValidationByTheTrainingOperatingPoint) {
  const LoadedData d = firstOrder(1000, 0.01, 0.5, 2.0, 1);
  const PreparedData p = prepareData(d, nullptr, 0.7);
  ASSERT_EQ(p.train.y.size(), 700);
  ASSERT_EQ(p.check.y.size(), 300);
  ASSERT_EQ(p.tTrain.size(), 700u);
  ASSERT_EQ(p.tCheck.size(), 300u);
  EXPECT_DOUBLE_EQ(p.tCheck.front(), d.t[700]);
  // The training data has zero mean; the validation data is the raw data less the training's means.
  EXPECT_NEAR(p.train.u.mean(), 0.0, 1e-12);
  EXPECT_NEAR(p.train.y.mean(), 0.0, 1e-12);
  EXPECT_NEAR(p.u0, d.data.u.head(700).mean(), 1e-12);
  EXPECT_NEAR(p.y0, d.data.y.head(700).mean(), 1e-12);
  EXPECT_NEAR(p.check.y[0], d.data.y[700] - p.y0, 1e-12);
  EXPECT_NEAR(p.check.u[5], d.data.u[705] - p.u0, 1e-12);
}

TEST(IdentWorkflow, ASeparateValidationFileMustShareTheSampleTime) {
  const LoadedData d = firstOrder(600, 0.01, 0, 0, 2), same = firstOrder(300, 0.01, 0, 0, 3),
                   other = firstOrder(300, 0.02, 0, 0, 3);
  const PreparedData p = prepareData(d, &same, 0.7);
  EXPECT_EQ(p.train.y.size(), 600);
  EXPECT_EQ(p.check.y.size(), 300);
  try {
    (void)prepareData(d, &other, 0.7);
    FAIL() << "a validation file at another sample time was taken";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("sampled at 20 ms, the training data at 10 ms"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)prepareData(d, nullptr, 0.05), DataError);
  EXPECT_THROW((void)prepareData(d, nullptr, 0.99), DataError);
}

TEST(IdentWorkflow, EveryStructureFitsAndEvaluatesLikeTheDirectCalls) {
  const PreparedData p = prepareData(firstOrder(1500, 0.01, 0.3, -1.0, 4), nullptr, 0.7);
  for (const char* s : {"arx", "armax", "oe", "bj"}) {
    ModelSpec spec;
    spec.structure = s;
    spec.orders.na = 1;
    spec.orders.nb = 1;
    spec.orders.nc = 1;
    spec.orders.nd = 1;
    spec.orders.nf = 1;
    const FittedModel m = identify(p, spec);
    ASSERT_TRUE(m.poly) << s;
    EXPECT_DOUBLE_EQ(m.poly->u0, p.u0);
    EXPECT_DOUBLE_EQ(m.poly->y0, p.y0);
    const Evaluation e = evaluate(m, p);
    // The same numbers as the direct calls on the same data.
    EXPECT_DOUBLE_EQ(e.trainFitPercent, fitPercent(p.train.y, m.poly->simulate(p.train.u, p.train.y))) << s;
    EXPECT_DOUBLE_EQ(e.validation.fitPercent, validate(*m.poly, p.check.u, p.check.y).fitPercent) << s;
    EXPECT_GT(e.validation.fitPercent, 95.0) << s;  // noise-free first order (the start's transient aside)
    EXPECT_EQ(e.simCheck.size(), p.check.y.size());
  }
  ModelSpec bad;
  bad.structure = "narmax";
  EXPECT_THROW((void)identify(p, bad), std::invalid_argument);
}

TEST(IdentWorkflow, TheNeuralModelIsValidatedOnTheValidationDataAndSavedWithItsOperatingPoint) {
  const PreparedData p = prepareData(firstOrder(800, 0.01, 0.2, 1.5, 5), nullptr, 0.7);
  ModelSpec spec;
  spec.structure = "nn";
  spec.neural.hidden = parseHiddenLayers("8, 8");
  spec.neural.epochs = 40;
  const FittedModel m = identify(p, spec);
  ASSERT_TRUE(m.neural);
  const Evaluation e = evaluate(m, p);
  EXPECT_EQ(m.neural->validationLoss.size(), m.neural->trainLoss.size());
  EXPECT_DOUBLE_EQ(e.validation.oneStepFitPercent, fitPercent(p.check.y, m.neural->predict(p.check.u, p.check.y)));
  EXPECT_FALSE(e.validation.correlations.auto_.empty());

  const auto dir = std::filesystem::temp_directory_path() / "wb_ident_workflow";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "nn.json").string();
  saveModel(m, file);
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("type"), "nn");
  EXPECT_DOUBLE_EQ(j.at("u0").get<double>(), p.u0);
  EXPECT_DOUBLE_EQ(j.at("y0").get<double>(), p.y0);
  EXPECT_THROW(saveModel(m, (dir / "no/such/dir/nn.json").string()), DataError);
  // A neural model does not drive the simulated link; a polynomial one does.
  EXPECT_THROW((void)axisResponseFromJson(j, 0, "nn.json"), std::invalid_argument);
  ModelSpec arx;
  const FittedModel a = identify(p, arx);
  const auto r = axisResponseFromJson(toJson(a), 2, "arx.json");
  EXPECT_EQ(r.axis, 2);
  EXPECT_DOUBLE_EQ(r.u0, p.u0);
  std::filesystem::remove_all(dir);
}

TEST(IdentWorkflow, HiddenLayersAndDetrendNamesAreParsedOrRefusedByName) {
  EXPECT_EQ(parseHiddenLayers("32,32"), (std::vector<int>{32, 32}));
  EXPECT_EQ(parseHiddenLayers(" 4 , 16 "), (std::vector<int>{4, 16}));
  for (const char* bad : {"0", "513", "8,x", "8.5", ""}) EXPECT_THROW((void)parseHiddenLayers(bad), std::invalid_argument) << bad;
  try {
    (void)parseHiddenLayers("16,abc");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'abc'"), std::string::npos);
  }
  Detrend d;
  EXPECT_TRUE(parseDetrend("linear", d));
  EXPECT_EQ(d, Detrend::Linear);
  EXPECT_FALSE(parseDetrend("median", d));
}

TEST(IdentWorkflow, TheOrderScanValidatesEachOrderAndTheExcitationChecksOnAnotherSignal) {
  const PreparedData p = prepareData(firstOrder(1200, 0.01, 0, 0, 6), nullptr, 0.7);
  const auto rows = orderScan(p, 1, 3, 1, 3, 1);
  ASSERT_EQ(rows.size(), 9u);
  for (const auto& r : rows) {
    ASSERT_TRUE(r.stable);
    EXPECT_GT(r.validationFitPercent, 95.0);
  }
  ExcitationOptions o;
  o.signal = Signal::Prbs;
  o.amplitude = 0.1;
  o.duration = 3;
  const ExcitationOptions v = validationExcitation(o);
  EXPECT_EQ(v.signal, Signal::Square);
  EXPECT_DOUBLE_EQ(v.amplitude, 0.15);
  EXPECT_DOUBLE_EQ(v.duration, 2.0);
  const wb::model::RobotModel m = wb::model::loadRobot("rv2f");
  const PreparedData e = exciteForIdentification(m, 1, o, 3.5e-3);
  EXPECT_GT(e.train.y.size(), 800);
  EXPECT_GT(e.check.y.size(), 500);
  EXPECT_NEAR(e.train.y.mean(), 0.0, 1e-9);
  EXPECT_EQ(e.tTrain.size(), static_cast<std::size_t>(e.train.y.size()));
}
