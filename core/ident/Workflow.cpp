// SPDX-License-Identifier: Apache-2.0
#include "ident/Workflow.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "ident/Polynomial.hpp"

namespace wb::ident {
namespace {

// The training's operating point applied to the validation data, so both are one model's.
void shiftToOperatingPoint(PreparedData& p, const IdData& train, IdData check, Detrend how) {
  p.train = detrend(train, how, &p.u0, &p.y0);
  check.u.array() -= p.u0;
  check.y.array() -= p.y0;
  p.check = std::move(check);
}

std::string seconds(double s) {
  std::ostringstream o;
  o << s * 1e3 << " ms";
  return o.str();
}

}  // namespace

bool parseDetrend(const std::string& name, Detrend& out) {
  if (name == "none") out = Detrend::None;
  else if (name == "mean") out = Detrend::Mean;
  else if (name == "linear") out = Detrend::Linear;
  else return false;
  return true;
}

PreparedData prepareData(const LoadedData& data, const LoadedData* validation, double trainShare, Detrend how) {
  PreparedData p;
  p.warnings = data.warnings;
  IdData train, check;
  if (!validation) {
    if (!(trainShare > 0.1 && trainShare < 0.95))
      throw DataError("the training share " + std::to_string(trainShare) + " is not in (0.1, 0.95)");
    std::tie(train, check) = split(data.data, trainShare);
    const auto n = static_cast<std::size_t>(train.y.size());
    p.tTrain.assign(data.t.begin(), data.t.begin() + static_cast<std::ptrdiff_t>(std::min(n, data.t.size())));
    if (n < data.t.size()) p.tCheck.assign(data.t.begin() + static_cast<std::ptrdiff_t>(n), data.t.end());
  } else {
    train = data.data;
    check = validation->data;
    if (std::abs(check.dt - train.dt) > 1e-6 * train.dt)
      throw DataError("the validation data is sampled at " + seconds(check.dt) + ", the training data at " + seconds(train.dt));
    p.tTrain = data.t;
    p.tCheck = validation->t;
    p.warnings.insert(p.warnings.end(), validation->warnings.begin(), validation->warnings.end());
  }
  shiftToOperatingPoint(p, train, std::move(check), how);
  return p;
}

ExcitationOptions validationExcitation(const ExcitationOptions& training) {
  ExcitationOptions v;
  v.signal = Signal::Square;
  v.amplitude = 1.5 * training.amplitude;
  v.period = 1.0;
  v.duration = std::max(2.0, training.duration / 2);
  return v;
}

PreparedData exciteForIdentification(const model::RobotModel& m, int axis, const ExcitationOptions& o, double period) {
  const ExcitationRun train = runExcitation(m, axis, o, period);
  const ExcitationRun check = runExcitation(m, axis, validationExcitation(o), period);
  PreparedData p;
  p.warnings = train.warnings;
  p.tTrain = train.t;
  p.tCheck = check.t;
  shiftToOperatingPoint(p, train.data(), check.data(), Detrend::Mean);
  return p;
}

std::vector<int> parseHiddenLayers(const std::string& text) {
  std::vector<int> sizes;
  std::istringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    const auto first = part.find_first_not_of(" \t"), last = part.find_last_not_of(" \t");
    if (first == std::string::npos) continue;
    const std::string item = part.substr(first, last - first + 1);
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || n < 1 || n > 512) throw std::invalid_argument("hidden layer '" + item + "' is not a size 1..512");
    sizes.push_back(n);
  }
  if (sizes.empty()) throw std::invalid_argument("no hidden layer sizes in '" + text + "'");
  return sizes;
}

Eigen::VectorXd FittedModel::simulate(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const {
  return poly ? poly->simulate(u, y) : neural->simulate(u, y);
}

Eigen::VectorXd FittedModel::predict(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const {
  return poly ? poly->predict(u, y) : neural->predict(u, y);
}

FittedModel identify(const PreparedData& d, const ModelSpec& spec) {
  FittedModel m;
  m.structure = spec.structure;
  m.u0 = d.u0;
  m.y0 = d.y0;
  if (spec.structure == "nn") {
    m.neural = trainNeural(d.train, &d.check, spec.neural);
    return m;
  }
  Structure s;
  if (!parseStructure(spec.structure, s))
    throw std::invalid_argument("model structure '" + spec.structure + "' is not arx, armax, oe, bj or nn");
  PemReport report;
  m.poly = fitModel(d.train, s, spec.orders, spec.pem, &report);
  m.poly->u0 = d.u0;
  m.poly->y0 = d.y0;
  m.iterations = report.iterations;
  return m;
}

Evaluation evaluate(const FittedModel& m, const PreparedData& d) {
  Evaluation e;
  e.simTrain = m.simulate(d.train.u, d.train.y);
  e.simCheck = m.simulate(d.check.u, d.check.y);
  e.trainFitPercent = fitPercent(d.train.y, e.simTrain);
  if (m.poly) {
    e.validation = validate(*m.poly, d.check.u, d.check.y);
  } else {
    const Eigen::VectorXd oneStep = m.predict(d.check.u, d.check.y);
    e.validation.fitPercent = fitPercent(d.check.y, e.simCheck);
    e.validation.oneStepFitPercent = fitPercent(d.check.y, oneStep);
    e.validation.correlations = residualCorrelations(d.check.u, d.check.y - oneStep);
  }
  return e;
}

nlohmann::json toJson(const FittedModel& m) {
  nlohmann::json j = m.poly ? toJson(*m.poly) : toJson(*m.neural);
  j["u0"] = m.u0;
  j["y0"] = m.y0;
  return j;
}

FittedModel fittedModelFromJson(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw std::runtime_error("model: expected an object with a 'type'");
  FittedModel m;
  m.structure = j["type"].get<std::string>();
  if (m.structure == "nn") m.neural = neuralModelFromJson(j);
  else m.poly = polyModelFromJson(j);
  auto num = [&](const char* k) {
    if (!j.contains(k)) return 0.0;
    if (!j[k].is_number() || !std::isfinite(j[k].get<double>())) throw std::runtime_error(std::string("model: '") + k + "' must be a number");
    return j[k].get<double>();
  };
  m.u0 = num("u0");
  m.y0 = num("y0");
  return m;
}

void saveModel(const FittedModel& m, const std::string& path) {
  std::ofstream f(path);
  if (!(f << toJson(m).dump(2) << "\n")) throw DataError(path + ": cannot be written");
}

link::AxisResponse axisResponseFromJson(const nlohmann::json& model, int axis, const std::string& source) {
  if (model.is_object() && model.contains("type") && model["type"] == "nn")
    throw std::invalid_argument("a neural model does not drive the simulated link; save an arx, armax, oe or bj model");
  return toAxisResponse(polyModelFromJson(model), axis, source);
}

link::AxisResponse loadAxisModelFile(const std::string& path, int axis) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path, {}, "cannot be read");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw DataError(path, {}, std::string("not JSON (") + e.what() + ")");
  }
  try {
    return axisResponseFromJson(j, axis, path);
  } catch (const std::exception& e) {
    throw DataError(path, {}, e.what());
  }
}

std::vector<ScannedOrder> orderScan(const PreparedData& d, int naMin, int naMax, int nbMin, int nbMax, int nk) {
  std::vector<ScannedOrder> out;
  for (const OrderScanRow& r : arxOrderScan(d.train, naMin, naMax, nbMin, nbMax, nk)) {
    ScannedOrder s;
    s.row = r;
    const PolyModel m = fitArx(d.train, r.na, r.nb, r.nk);
    s.stable = isStable(m.A);
    if (s.stable) s.validationFitPercent = fitPercent(d.check.y, m.simulate(d.check.u, d.check.y));
    out.push_back(s);
  }
  return out;
}

}  // namespace wb::ident
