// SPDX-License-Identifier: Apache-2.0
#include "ident/PolyModel.hpp"

#include <nlohmann/json.hpp>
#include <algorithm>
#include <stdexcept>

#include "ident/Polynomial.hpp"

namespace wb::ident {

const char* structureName(Structure s) {
  switch (s) {
    case Structure::Arx: return "arx";
    case Structure::Armax: return "armax";
    case Structure::Oe: return "oe";
    case Structure::Bj: return "bj";
  }
  return "?";
}

bool parseStructure(const std::string& name, Structure& out) {
  if (name == "arx") out = Structure::Arx;
  else if (name == "armax") out = Structure::Armax;
  else if (name == "oe") out = Structure::Oe;
  else if (name == "bj") out = Structure::Bj;
  else return false;
  return true;
}

Orders PolyModel::orders() const {
  Orders o;
  o.na = static_cast<int>(A.size()) - 1;
  o.nb = static_cast<int>(B.size()) - nk;
  o.nc = static_cast<int>(C.size()) - 1;
  o.nd = static_cast<int>(D.size()) - 1;
  o.nf = static_cast<int>(F.size()) - 1;
  o.nk = nk;
  return o;
}

int PolyModel::parameterCount() const {
  const Orders o = orders();
  return o.na + o.nb + o.nc + o.nd + o.nf;
}

Eigen::VectorXd PolyModel::simulate(const Eigen::VectorXd& u) const { return filter(B, polyMul(A, F), u); }

Eigen::VectorXd PolyModel::simulate(const Eigen::VectorXd& u, const Eigen::VectorXd& yMeasured) const {
  const Eigen::VectorXd den = polyMul(A, F);
  const Eigen::Index n = u.size(), n0 = std::min<Eigen::Index>(den.size() - 1, std::min(n, yMeasured.size()));
  Eigen::VectorXd y(n);
  for (Eigen::Index t = 0; t < n; ++t) {
    if (t < n0) {
      y[t] = yMeasured[t];
      continue;
    }
    double s = 0;
    for (Eigen::Index k = 0; k < B.size() && k <= t; ++k) s += B[k] * u[t - k];
    for (Eigen::Index k = 1; k < den.size(); ++k) s -= den[k] * y[t - k];
    y[t] = s / den[0];
  }
  return y;
}

Eigen::VectorXd PolyModel::predict(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const {
  return filter(polyMul(D, B), polyMul(C, F), u) + y - filter(polyMul(D, A), C, y);
}

Eigen::VectorXd PolyModel::residuals(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const { return y - predict(u, y); }

double PolyModel::gain() const {
  const double den = A.sum() * F.sum();
  return den == 0 ? 0 : B.sum() / den;
}

link::AxisResponse toAxisResponse(const PolyModel& m, int axis, const std::string& source) {
  const Eigen::VectorXd den = polyMul(m.A, m.F);
  if (m.B.size() > link::AxisResponse::kMax || den.size() > link::AxisResponse::kMax)
    throw std::invalid_argument("model: orders above " + std::to_string(link::AxisResponse::kMax - 1) +
                                " do not fit a simulated axis");
  link::AxisResponse r;
  r.axis = axis;
  r.nNum = static_cast<int>(m.B.size());
  r.nDen = static_cast<int>(den.size());
  for (int k = 0; k < r.nNum; ++k) r.num[static_cast<std::size_t>(k)] = m.B[k];
  for (int k = 0; k < r.nDen; ++k) r.den[static_cast<std::size_t>(k)] = den[k];
  r.u0 = m.u0;
  r.y0 = m.y0;
  r.dt = m.dt;
  r.source = source;
  return r;
}

namespace {
nlohmann::json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
Eigen::VectorXd readPoly(const nlohmann::json& j, const char* key, bool monic) {
  if (!j.contains(key)) {
    if (monic) return Eigen::VectorXd::Ones(1);
    throw std::runtime_error(std::string("model: '") + key + "' is missing");
  }
  const auto& a = j.at(key);
  if (!a.is_array() || a.empty())
    throw std::runtime_error(std::string("model: '") + key + "' must be a non-empty array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number())
      throw std::runtime_error(std::string("model: '") + key + "' element " + std::to_string(i) + " is not a number");
    v[static_cast<Eigen::Index>(i)] = a[i].get<double>();
  }
  if (monic && v[0] != 1.0) throw std::runtime_error(std::string("model: '") + key + "' must start with 1 (monic)");
  return v;
}
}  // namespace

nlohmann::json toJson(const PolyModel& m) {
  const Orders o = m.orders();
  return {{"type", structureName(m.structure)},
          {"A", vec(m.A)},
          {"B", vec(m.B)},
          {"C", vec(m.C)},
          {"D", vec(m.D)},
          {"F", vec(m.F)},
          {"nk", m.nk},
          {"dt", m.dt},
          {"orders", {{"na", o.na}, {"nb", o.nb}, {"nc", o.nc}, {"nd", o.nd}, {"nf", o.nf}, {"nk", o.nk}}},
          {"u0", m.u0},
          {"y0", m.y0},
          {"fit_percent", m.fitPercent},
          {"loss", m.loss}};
}

PolyModel polyModelFromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("model: want a JSON object");
  PolyModel m;
  if (!j.contains("type") || !j["type"].is_string() || !parseStructure(j["type"].get<std::string>(), m.structure))
    throw std::runtime_error("model: 'type' must be arx, armax, oe or bj");
  m.A = readPoly(j, "A", true);
  m.B = readPoly(j, "B", false);
  m.C = readPoly(j, "C", true);
  m.D = readPoly(j, "D", true);
  m.F = readPoly(j, "F", true);
  if (!j.contains("nk") || !j["nk"].is_number_integer() || j["nk"].get<int>() < 0)
    throw std::runtime_error("model: 'nk' must be an integer >= 0");
  m.nk = j["nk"].get<int>();
  if (m.nk >= m.B.size()) throw std::runtime_error("model: 'B' must hold nk leading zeros and at least one coefficient");
  if (!j.contains("dt") || !j["dt"].is_number() || !(j["dt"].get<double>() > 0))
    throw std::runtime_error("model: 'dt' must be a sample time > 0 s");
  m.dt = j["dt"].get<double>();
  m.u0 = j.value("u0", 0.0);
  m.y0 = j.value("y0", 0.0);
  m.fitPercent = j.value("fit_percent", 0.0);
  m.loss = j.value("loss", 0.0);
  return m;
}

}  // namespace wb::ident
