// SPDX-License-Identifier: Apache-2.0
#pragma once
// The identification workflow that the Identification panel and `workbench-cli identify`
// share, so both give the same numbers from the same data:
//  1. prepare: training and validation data at one sample time, the training data
//     detrended and the validation data shifted by the training's operating point (u0, y0);
//  2. fit any structure (ARX, ARMAX, OE, BJ or the neural model, validated on the
//     validation data for its early stopping);
//  3. evaluate the model on both parts (simulation fits, one-step fit, residuals);
//  4. save it with its operating point.
// Refusals throw DataError (data) or std::invalid_argument (options), naming what and why.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/Dataset.hpp"
#include "ident/Estimation.hpp"
#include "ident/Excitation.hpp"
#include "ident/NeuralModel.hpp"
#include "ident/PolyModel.hpp"
#include "ident/Validation.hpp"
#include "model/RobotModel.hpp"

namespace wb::ident {

struct PreparedData {
  IdData train, check;                 ///< both relative to the training's operating point
  std::vector<double> tTrain, tCheck;  ///< s, each part's own time stamps
  double u0 = 0, y0 = 0;               ///< the training's operating point
  std::vector<std::string> warnings;   ///< the files' (resampling and the like)
};

/// Train on the first `trainShare` of `data` (0.1 < share < 0.95) and validate on the rest,
/// or, when `validation` is given, train on all of `data` and validate on `validation`,
/// which must share its sample time. Throws DataError.
[[nodiscard]] PreparedData prepareData(const LoadedData& data, const LoadedData* validation, double trainShare,
                                       Detrend how = Detrend::Mean);
/// Parse "none", "mean" or "linear".
[[nodiscard]] bool parseDetrend(const std::string& name, Detrend& out);

/// The excitation policy for identification on the simulated arm: the training run as asked,
/// and a validation run with a different signal (a square wave of 1.5 times the amplitude
/// and a 1 s period, half as long but at least 2 s), so a model is checked on data it was not
/// fitted to.
[[nodiscard]] ExcitationOptions validationExcitation(const ExcitationOptions& training);
/// Both runs on the simulated controller at `period`, prepared as prepareData (mean detrend);
/// the training run's warnings (an amplitude clipped to the range) are kept.
/// Throws std::invalid_argument for a bad axis or options.
[[nodiscard]] PreparedData exciteForIdentification(const model::RobotModel& m, int axis, const ExcitationOptions& o,
                                                   double period);

/// "32,32" -> {32, 32}; throws std::invalid_argument naming a layer that is not 1..512.
[[nodiscard]] std::vector<int> parseHiddenLayers(const std::string& text);

struct ModelSpec {
  std::string structure = "arx";  ///< arx, armax, oe, bj or nn
  Orders orders;                  ///< the polynomial structures'
  NeuralOptions neural;           ///< nn's (progress and cancel included)
  PemOptions pem;                 ///< ARMAX, OE, BJ's (progress and cancel included)
};

/// A fitted model of either kind, with the operating point it was fitted about.
struct FittedModel {
  std::string structure;  ///< as in ModelSpec
  std::optional<PolyModel> poly;
  std::optional<NeuralModel> neural;
  double u0 = 0, y0 = 0;
  int iterations = 0;  ///< PEM iterations (0 for ARX and nn)
  /// Free run from the first outputs of y, and the one-step prediction.
  [[nodiscard]] Eigen::VectorXd simulate(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const;
  [[nodiscard]] Eigen::VectorXd predict(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const;
};

/// Fit `spec` on the prepared data. Throws std::invalid_argument for a bad structure or orders.
[[nodiscard]] FittedModel identify(const PreparedData& d, const ModelSpec& spec);

struct Evaluation {
  double trainFitPercent = 0;  ///< simulation fit on the training data
  Validation validation;       ///< on the validation data
  Eigen::VectorXd simTrain, simCheck;
};
/// Any model on both parts of the data.
[[nodiscard]] Evaluation evaluate(const FittedModel& m, const PreparedData& d);

/// The model's JSON, its operating point included for both kinds.
[[nodiscard]] nlohmann::json toJson(const FittedModel& m);
/// A model back from toJson (a session keeps its models so); throws std::runtime_error or
/// std::invalid_argument naming what is wrong.
[[nodiscard]] FittedModel fittedModelFromJson(const nlohmann::json& j);
/// Write toJson(m) to `path`; throws DataError "PATH: cannot be written".
void saveModel(const FittedModel& m, const std::string& path);

/// A saved model as a simulated axis (0-based `axis`); a neural model is refused (the link
/// runs polynomial responses). Throws std::runtime_error / std::invalid_argument naming why.
[[nodiscard]] link::AxisResponse axisResponseFromJson(const nlohmann::json& model, int axis, const std::string& source);
/// The same from a saved model file; throws DataError naming the file and why.
[[nodiscard]] link::AxisResponse loadAxisModelFile(const std::string& path, int axis);

struct ScannedOrder {
  OrderScanRow row;
  bool stable = false;              ///< A's roots inside the unit circle
  double validationFitPercent = 0;  ///< 0 when unstable
};
/// ARX over na in [naMin, naMax], nb in [nbMin, nbMax] (least AIC first), each validated.
[[nodiscard]] std::vector<ScannedOrder> orderScan(const PreparedData& d, int naMin, int naMax, int nbMin, int nbMax, int nk);

}  // namespace wb::ident
