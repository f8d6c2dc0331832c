// SPDX-License-Identifier: Apache-2.0
#include "ident/NeuralModel.hpp"

#include "ident/Dataset.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <stdexcept>

namespace wb::ident {

namespace {
/// Rows: the samples t >= kPast; x = [y(t-1..t-5), u(t-1), u(t)], target y(t) - y(t-1).
void samples(const IdData& d, Eigen::MatrixXd& X, Eigen::VectorXd& T) {
  const Eigen::Index n = d.y.size() - NeuralModel::kPast;
  X.resize(n, NeuralModel::kInputs);
  T.resize(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::Index t = r + NeuralModel::kPast;
    for (int k = 0; k < NeuralModel::kPast; ++k) X(r, k) = d.y[t - 1 - k];
    X(r, NeuralModel::kPast) = d.u[t - 1];
    X(r, NeuralModel::kPast + 1) = d.u[t];
    T[r] = d.y[t] - d.y[t - 1];
  }
}

struct Net {
  std::vector<Eigen::MatrixXd>& W;
  std::vector<Eigen::VectorXd>& b;
  /// Forward on a batch (columns = samples); keeps the activations for backward.
  Eigen::RowVectorXd forward(const Eigen::MatrixXd& X, std::vector<Eigen::MatrixXd>& act) const {
    act.resize(W.size() + 1);
    act[0] = X;
    for (std::size_t l = 0; l < W.size(); ++l) {
      Eigen::MatrixXd z = (W[l] * act[l]).colwise() + b[l];
      if (l + 1 < W.size()) z = z.cwiseMax(0.0);
      act[l + 1] = z;
    }
    return act.back().row(0);
  }
};

double mse(const Net& net, const Eigen::MatrixXd& Xn, const Eigen::VectorXd& Tn) {
  if (Xn.cols() == 0) return 0;
  std::vector<Eigen::MatrixXd> act;
  const Eigen::RowVectorXd p = net.forward(Xn, act);
  return (p.transpose() - Tn).squaredNorm() / static_cast<double>(Tn.size());
}
}  // namespace

double NeuralModel::evaluate(const double* x) const {
  Eigen::VectorXd a(kInputs);
  for (int i = 0; i < kInputs; ++i) a[i] = (x[i] - inMean[i]) / inStd[i];
  for (std::size_t l = 0; l < W.size(); ++l) {
    Eigen::VectorXd z = W[l] * a + b[l];
    if (l + 1 < W.size()) z = z.cwiseMax(0.0);
    a = z;
  }
  return a[0] * outStd + outMean;
}

Eigen::VectorXd NeuralModel::predict(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const {
  Eigen::VectorXd p = y;
  double x[kInputs];
  for (Eigen::Index t = kPast; t < y.size(); ++t) {
    for (int k = 0; k < kPast; ++k) x[k] = y[t - 1 - k];
    x[kPast] = u[t - 1];
    x[kPast + 1] = u[t];
    p[t] = y[t - 1] + evaluate(x);
  }
  return p;
}

Eigen::VectorXd NeuralModel::simulate(const Eigen::VectorXd& u, const Eigen::VectorXd& y0) const {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(u.size());
  s.head(std::min<Eigen::Index>(kPast, y0.size())) = y0.head(std::min<Eigen::Index>(kPast, y0.size()));
  double x[kInputs];
  for (Eigen::Index t = kPast; t < u.size(); ++t) {
    for (int k = 0; k < kPast; ++k) x[k] = s[t - 1 - k];
    x[kPast] = u[t - 1];
    x[kPast + 1] = u[t];
    s[t] = s[t - 1] + evaluate(x);
  }
  return s;
}

NeuralModel trainNeural(const IdData& trainIn, const IdData* validationIn, const NeuralOptions& opt) {
  if (trainIn.y.size() != trainIn.u.size() || trainIn.y.size() < 50)
    throw std::invalid_argument("neural model: want at least 50 samples of matching input and output");
  if (opt.hidden.empty() || opt.epochs < 1 || opt.batch < 1 || !(opt.learningRate > 0))
    throw std::invalid_argument("neural model: want hidden layers, epochs >= 1, batch >= 1 and a learning rate > 0");
  IdData train = trainIn, valid;
  if (validationIn) {
    valid = *validationIn;
  } else {
    const auto parts = split(trainIn, 1.0 - opt.validationShare);
    train = parts.first;
    valid = parts.second;
  }
  Eigen::MatrixXd X, Xv;
  Eigen::VectorXd T, Tv;
  samples(train, X, T);
  samples(valid, Xv, Tv);
  NeuralModel m;
  m.dt = trainIn.dt;
  m.inMean = X.colwise().mean().transpose();
  m.inStd = ((X.rowwise() - m.inMean.transpose()).array().square().colwise().mean().sqrt()).transpose().cwiseMax(1e-9);
  m.outMean = T.mean();
  m.outStd = std::max(std::sqrt((T.array() - m.outMean).square().mean()), 1e-12);
  auto norm = [&](const Eigen::MatrixXd& A) -> Eigen::MatrixXd {  // samples as columns
    return ((A.rowwise() - m.inMean.transpose()).array().rowwise() / m.inStd.transpose().array()).matrix().transpose();
  };
  const Eigen::MatrixXd Xn = norm(X), Xvn = Xv.rows() ? norm(Xv) : Eigen::MatrixXd(NeuralModel::kInputs, 0);
  const Eigen::VectorXd Tn = (T.array() - m.outMean) / m.outStd, Tvn = (Tv.array() - m.outMean) / m.outStd;

  m.layers.push_back(NeuralModel::kInputs);
  for (int h : opt.hidden) m.layers.push_back(h);
  m.layers.push_back(1);
  std::mt19937 rng(opt.seed);
  for (std::size_t l = 0; l + 1 < m.layers.size(); ++l) {
    std::normal_distribution<double> g(0.0, std::sqrt(2.0 / m.layers[l]));  // He initialisation for ReLU
    Eigen::MatrixXd w(m.layers[l + 1], m.layers[l]);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = g(rng);
    m.W.push_back(w);
    m.b.push_back(Eigen::VectorXd::Zero(m.layers[l + 1]));
  }
  Net net{m.W, m.b};
  // Adam state.
  std::vector<Eigen::MatrixXd> mW, vW;
  std::vector<Eigen::VectorXd> mb, vb;
  for (std::size_t l = 0; l < m.W.size(); ++l) {
    mW.push_back(Eigen::MatrixXd::Zero(m.W[l].rows(), m.W[l].cols()));
    vW.push_back(mW.back());
    mb.push_back(Eigen::VectorXd::Zero(m.b[l].size()));
    vb.push_back(mb.back());
  }
  const double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  long step = 0;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(Xn.cols()));
  std::iota(order.begin(), order.end(), 0);
  double best = 1e300;
  std::vector<Eigen::MatrixXd> bestW = m.W;
  std::vector<Eigen::VectorXd> bestB = m.b;
  int since = 0;
  std::vector<Eigen::MatrixXd> act;
  for (int epoch = 1; epoch <= opt.epochs; ++epoch) {
    if (opt.cancel && opt.cancel->load()) {
      m.cancelled = true;
      break;
    }
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t start = 0; start < order.size(); start += static_cast<std::size_t>(opt.batch)) {
      const std::size_t end = std::min(order.size(), start + static_cast<std::size_t>(opt.batch));
      const auto nb = static_cast<Eigen::Index>(end - start);
      Eigen::MatrixXd xb(NeuralModel::kInputs, nb);
      Eigen::RowVectorXd tb(nb);
      for (Eigen::Index i = 0; i < nb; ++i) {
        xb.col(i) = Xn.col(order[start + static_cast<std::size_t>(i)]);
        tb[i] = Tn[order[start + static_cast<std::size_t>(i)]];
      }
      const Eigen::RowVectorXd p = net.forward(xb, act);
      Eigen::MatrixXd delta = (2.0 / static_cast<double>(nb)) * (p - tb);  // d MSE / d output
      ++step;
      for (int l = static_cast<int>(m.W.size()) - 1; l >= 0; --l) {
        const auto L = static_cast<std::size_t>(l);
        const Eigen::MatrixXd gW = delta * act[L].transpose();
        const Eigen::VectorXd gb = delta.rowwise().sum();
        if (l > 0) {
          delta = (m.W[L].transpose() * delta).array() * (act[L].array() > 0).cast<double>();
        }
        mW[L] = beta1 * mW[L] + (1 - beta1) * gW;
        vW[L] = beta2 * vW[L] + (1 - beta2) * gW.cwiseProduct(gW);
        mb[L] = beta1 * mb[L] + (1 - beta1) * gb;
        vb[L] = beta2 * vb[L] + (1 - beta2) * gb.cwiseProduct(gb);
        const double c1 = 1 - std::pow(beta1, static_cast<double>(step)), c2 = 1 - std::pow(beta2, static_cast<double>(step));
        m.W[L].array() -= opt.learningRate * (mW[L].array() / c1) / ((vW[L].array() / c2).sqrt() + eps);
        m.b[L].array() -= opt.learningRate * (mb[L].array() / c1) / ((vb[L].array() / c2).sqrt() + eps);
      }
    }
    const double lt = mse(net, Xn, Tn), lv = Xvn.cols() ? mse(net, Xvn, Tvn) : lt;
    m.trainLoss.push_back(lt);
    m.validationLoss.push_back(lv);
    if (opt.progress) opt.progress(epoch, lt, lv);
    if (lv < best) {
      best = lv;
      bestW = m.W;
      bestB = m.b;
      m.bestEpoch = epoch;
      since = 0;
    } else if (++since >= opt.patience) {
      break;
    }
  }
  m.W = bestW;
  m.b = bestB;
  return m;
}

nlohmann::json toJson(const NeuralModel& m) {
  nlohmann::json layers = nlohmann::json::array();
  for (std::size_t l = 0; l < m.W.size(); ++l) {
    nlohmann::json w = nlohmann::json::array();
    for (Eigen::Index r = 0; r < m.W[l].rows(); ++r) {
      std::vector<double> row(static_cast<std::size_t>(m.W[l].cols()));
      for (Eigen::Index c = 0; c < m.W[l].cols(); ++c) row[static_cast<std::size_t>(c)] = m.W[l](r, c);
      w.push_back(row);
    }
    layers.push_back({{"W", w}, {"b", std::vector<double>(m.b[l].data(), m.b[l].data() + m.b[l].size())}});
  }
  return {{"type", "nn"},
          {"inputs", "y(t-1..t-5), u(t-1), u(t)"},
          {"output", "y(t) - y(t-1)"},
          {"sizes", m.layers},
          {"activation", "relu"},
          {"layers", layers},
          {"in_mean", std::vector<double>(m.inMean.data(), m.inMean.data() + m.inMean.size())},
          {"in_std", std::vector<double>(m.inStd.data(), m.inStd.data() + m.inStd.size())},
          {"out_mean", m.outMean},
          {"out_std", m.outStd},
          {"dt", m.dt},
          {"best_epoch", m.bestEpoch},
          {"train_loss", m.trainLoss},
          {"validation_loss", m.validationLoss}};
}

NeuralModel neuralModelFromJson(const nlohmann::json& j) {
  try {
    NeuralModel m;
    if (j.at("type").get<std::string>() != "nn") throw std::runtime_error("'type' is not nn");
    m.layers = j.at("sizes").get<std::vector<int>>();
    if (m.layers.size() < 2 || m.layers.front() != NeuralModel::kInputs || m.layers.back() != 1)
      throw std::runtime_error("'sizes' must run from 7 inputs to 1 output");
    const auto& L = j.at("layers");
    if (L.size() + 1 != m.layers.size()) throw std::runtime_error("'layers' does not match 'sizes'");
    for (std::size_t l = 0; l < L.size(); ++l) {
      const auto rows = L[l].at("W").get<std::vector<std::vector<double>>>();
      const auto bias = L[l].at("b").get<std::vector<double>>();
      const int out = m.layers[l + 1], in = m.layers[l];
      if (static_cast<int>(rows.size()) != out || static_cast<int>(bias.size()) != out)
        throw std::runtime_error("layer " + std::to_string(l) + ": want " + std::to_string(out) + " rows");
      Eigen::MatrixXd W(out, in);
      for (int r = 0; r < out; ++r) {
        if (static_cast<int>(rows[static_cast<std::size_t>(r)].size()) != in)
          throw std::runtime_error("layer " + std::to_string(l) + ": want " + std::to_string(in) + " columns");
        for (int c = 0; c < in; ++c) W(r, c) = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      }
      m.W.push_back(W);
      m.b.push_back(Eigen::Map<const Eigen::VectorXd>(bias.data(), out));
    }
    const auto im = j.at("in_mean").get<std::vector<double>>(), is = j.at("in_std").get<std::vector<double>>();
    if (im.size() != NeuralModel::kInputs || is.size() != NeuralModel::kInputs)
      throw std::runtime_error("'in_mean'/'in_std' want 7 values");
    m.inMean = Eigen::Map<const Eigen::VectorXd>(im.data(), NeuralModel::kInputs);
    m.inStd = Eigen::Map<const Eigen::VectorXd>(is.data(), NeuralModel::kInputs);
    m.outMean = j.at("out_mean").get<double>();
    m.outStd = j.at("out_std").get<double>();
    m.dt = j.at("dt").get<double>();
    m.bestEpoch = j.value("best_epoch", 0);
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("neural model: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("neural model: ") + e.what());
  }
}

}  // namespace wb::ident
