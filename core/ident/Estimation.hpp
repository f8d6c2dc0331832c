// SPDX-License-Identifier: Apache-2.0
#pragma once
// Estimating the polynomial models from input-output data of one axis.
//  - ARX by linear least squares on the regressors [-y(t-1..t-na), u(t-nk..t-nk-nb+1)],
//    solved by column-pivoting QR (not the normal equations, which square the condition);
//    order selection by AIC and FPE over a range.
//  - ARMAX, OE, Box-Jenkins by prediction-error minimisation: the one-step residuals
//    e = D/C (A y - B/F u) minimised by Levenberg-Marquardt with a forward-difference
//    Jacobian, started from ARX (ARMAX: its A, B; OE: the ARX A as F; BJ: the OE fit),
//    C, D and F kept stable after every step (roots reflected into the unit circle).
#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "ident/PolyModel.hpp"

namespace wb::ident {

struct IdData {
  Eigen::VectorXd u, y;  ///< input (e.g. the joint target) and output (the joint) per sample
  double dt = 0;         ///< s
};

/// Throws std::invalid_argument naming what is wrong (orders, data too short, dt).
PolyModel fitArx(const IdData& d, int na, int nb, int nk);

struct OrderScanRow {
  int na = 0, nb = 0, nk = 1, parameters = 0;
  double loss = 0, aic = 0, fpe = 0;  ///< V = mean squared residual; AIC = N ln V + 2 p; FPE = V (1 + p/N) / (1 - p/N)
};
/// ARX for every na in [naMin, naMax] and nb in [nbMin, nbMax]; best (least AIC) first.
std::vector<OrderScanRow> arxOrderScan(const IdData& d, int naMin, int naMax, int nbMin, int nbMax, int nk);

struct PemOptions {
  int maxIterations = 100;
  double tolerance = 1e-10;                                  ///< relative decrease of the loss that stops it
  std::function<void(int iteration, double loss)> progress;  ///< per iteration (may be empty)
  const std::atomic<bool>* cancel = nullptr;
};
struct PemReport {
  int iterations = 0;
  bool converged = false, cancelled = false;
  double initialLoss = 0, finalLoss = 0;
};

/// ARMAX (na, nb, nc, nk), OE (nb, nf, nk) or BJ (nb, nc, nd, nf, nk). ARX goes to fitArx.
PolyModel fitPem(const IdData& d, Structure s, const Orders& o, const PemOptions& opt = {}, PemReport* report = nullptr);
/// Either, by structure.
PolyModel fitModel(const IdData& d, Structure s, const Orders& o, const PemOptions& opt = {}, PemReport* report = nullptr);

}  // namespace wb::ident
