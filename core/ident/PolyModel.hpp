// SPDX-License-Identifier: Apache-2.0
#pragma once
// A linear black-box model of one axis in the general form
//     A(q) y(t) = B(q) / F(q) u(t) + C(q) / D(q) e(t)
// with polynomials in q^-1 (A, C, D, F monic; B with nk leading zeros for the delay), the
// structures ARX (C = D = F = 1), ARMAX (D = F = 1), OE (A = C = D = 1) and Box-Jenkins
// (A = 1). Models are data: JSON with structure, orders, coefficients, sample time and fit.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "link/AxisResponse.hpp"

namespace wb::ident {

enum class Structure { Arx, Armax, Oe, Bj };
const char* structureName(Structure s);
/// "arx", "armax", "oe", "bj"; false otherwise.
[[nodiscard]] bool parseStructure(const std::string& name, Structure& out);

struct Orders {
  int na = 0, nb = 1, nc = 0, nd = 0, nf = 0, nk = 1;
};

struct PolyModel {
  Structure structure = Structure::Arx;
  Eigen::VectorXd A = Eigen::VectorXd::Ones(1), B = Eigen::VectorXd::Zero(1), C = Eigen::VectorXd::Ones(1),
                  D = Eigen::VectorXd::Ones(1), F = Eigen::VectorXd::Ones(1);
  int nk = 1;
  double dt = 0;          ///< s
  double u0 = 0, y0 = 0;  ///< operating point the data was detrended by: y = y0 + model(u - u0)
  double fitPercent = 0;  ///< on the data it was fitted to (simulation)
  double loss = 0;        ///< mean squared one-step residual there

  Orders orders() const;
  int parameterCount() const;
  /// The noise-free response B / (A F) u (zero initial conditions).
  Eigen::VectorXd simulate(const Eigen::VectorXd& u) const;
  /// The same from the state the data is in: the first deg(A F) outputs are the measured
  /// ones (as the neural model starts from its five), the rest simulated from them.
  Eigen::VectorXd simulate(const Eigen::VectorXd& u, const Eigen::VectorXd& yMeasured) const;
  /// One-step-ahead prediction (D B / (C F)) u + (1 - D A / C) y.
  Eigen::VectorXd predict(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const;
  /// y - predict(u, y).
  Eigen::VectorXd residuals(const Eigen::VectorXd& u, const Eigen::VectorXd& y) const;
  /// The steady-state gain B(1) / (A(1) F(1)).
  double gain() const;
};

/// The model as a simulated axis (0-based `axis`): num = B, den = A F. Throws
/// std::invalid_argument when its orders exceed the link's capacity.
link::AxisResponse toAxisResponse(const PolyModel& m, int axis, const std::string& source = {});

nlohmann::json toJson(const PolyModel& m);
/// Throws std::runtime_error naming the field and the reason.
PolyModel polyModelFromJson(const nlohmann::json& j);

}  // namespace wb::ident
