// SPDX-License-Identifier: Apache-2.0
#pragma once
// The thesis's neural model of an axis: a feed-forward network with ReLU hidden layers whose
// inputs are the five past outputs and the previous and current control samples,
//     y(t) = y(t-1) + N(y(t-1..t-5), u(t-1), u(t)),
// (the network learns the increment, which keeps a free run from drifting on a constant),
// trained with mini-batch Adam on the training data, the loss per epoch on training and
// validation data, early stopping at the best validation loss. Inputs and output are
// normalised by the training data's statistics. Weights go to and come from JSON.
#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "ident/Estimation.hpp"

namespace wb::ident {

struct NeuralOptions {
  std::vector<int> hidden{32, 32};
  int epochs = 300;
  int batch = 32;
  double learningRate = 2e-3;
  int patience = 30;             ///< epochs without a better validation loss before stopping
  double validationShare = 0.2;  ///< of the training data, when no validation data is given
  unsigned seed = 1;
  std::function<void(int epoch, double train, double validation)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

class NeuralModel {
 public:
  static constexpr int kPast = 5;
  static constexpr int kInputs = kPast + 2;

  /// One-step prediction for every t >= kPast (the first kPast samples are y itself).
  Eigen::VectorXd predict(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const;
  /// Free run from the first kPast samples of y0 (the rest predicted from its own outputs).
  Eigen::VectorXd simulate(const Eigen::VectorXd& u, const Eigen::VectorXd& y0) const;
  double evaluate(const double* x) const;  ///< the increment for one input vector (not normalised)

  std::vector<int> layers;  ///< sizes, inputs first, output last
  std::vector<Eigen::MatrixXd> W;
  std::vector<Eigen::VectorXd> b;
  Eigen::VectorXd inMean, inStd;
  double outMean = 0, outStd = 1;
  double dt = 0;
  std::vector<double> trainLoss, validationLoss;  ///< per epoch (normalised MSE)
  int bestEpoch = 0;
  bool cancelled = false;
};

NeuralModel trainNeural(const IdData& train, const IdData* validation, const NeuralOptions& opt = {});

nlohmann::json toJson(const NeuralModel& m);
/// Throws std::runtime_error naming the field.
NeuralModel neuralModelFromJson(const nlohmann::json& j);

}  // namespace wb::ident
