// SPDX-License-Identifier: Apache-2.0
#include "ident/Estimation.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ident/Polynomial.hpp"
#include "ident/Validation.hpp"

namespace wb::ident {

namespace {
void checkData(const IdData& d, int needed) {
  if (d.u.size() != d.y.size()) throw std::invalid_argument("identification: input and output differ in length");
  if (!(d.dt > 0)) throw std::invalid_argument("identification: the sample time must be > 0 s");
  if (d.y.size() < needed)
    throw std::invalid_argument("identification: " + std::to_string(d.y.size()) +
                                " samples are too few for these orders (want at least " + std::to_string(needed) + ")");
}
void checkOrder(int v, int lo, const char* name) {
  if (v < lo || v > 50)
    throw std::invalid_argument(std::string("identification: ") + name + " = " + std::to_string(v) + " is not in " +
                                std::to_string(lo) + "..50");
}
double meanSquare(const Eigen::VectorXd& e, Eigen::Index from = 0) {
  const Eigen::Index n = e.size() - from;
  return n > 0 ? e.tail(n).squaredNorm() / static_cast<double>(n) : 0;
}
}  // namespace

PolyModel fitArx(const IdData& d, int na, int nb, int nk) {
  checkOrder(na, 0, "na");
  checkOrder(nb, 1, "nb");
  checkOrder(nk, 0, "nk");
  const int lag = std::max(na, nk + nb - 1);
  const int p = na + nb;
  checkData(d, lag + 2 * p + 1);
  const Eigen::Index N = d.y.size() - lag;
  Eigen::MatrixXd Phi(N, p);
  for (Eigen::Index r = 0; r < N; ++r) {
    const Eigen::Index t = r + lag;
    for (int i = 0; i < na; ++i) Phi(r, i) = -d.y[t - 1 - i];
    for (int j = 0; j < nb; ++j) Phi(r, na + j) = d.u[t - nk - j];
  }
  const Eigen::VectorXd theta = Phi.colPivHouseholderQr().solve(d.y.tail(N));
  PolyModel m;
  m.structure = Structure::Arx;
  m.dt = d.dt;
  m.nk = nk;
  m.A = Eigen::VectorXd::Ones(na + 1);
  m.A.tail(na) = theta.head(na);
  m.B = Eigen::VectorXd::Zero(nk + nb);
  m.B.tail(nb) = theta.tail(nb);
  m.loss = meanSquare(d.y.tail(N) - Phi * theta);
  m.fitPercent = fitPercent(d.y, m.simulate(d.u, d.y));
  return m;
}

std::vector<OrderScanRow> arxOrderScan(const IdData& d, int naMin, int naMax, int nbMin, int nbMax, int nk) {
  if (naMin > naMax || nbMin > nbMax) throw std::invalid_argument("order scan: empty range (min > max)");
  std::vector<OrderScanRow> rows;
  for (int na = naMin; na <= naMax; ++na)
    for (int nb = nbMin; nb <= nbMax; ++nb) {
      const PolyModel m = fitArx(d, na, nb, nk);
      OrderScanRow r;
      r.na = na;
      r.nb = nb;
      r.nk = nk;
      r.parameters = na + nb;
      r.loss = m.loss;
      const double N = static_cast<double>(d.y.size() - std::max(na, nk + nb - 1));
      const double V = std::max(r.loss, 1e-300);
      r.aic = N * std::log(V) + 2.0 * r.parameters;
      r.fpe = V * (1 + r.parameters / N) / (1 - r.parameters / N);
      rows.push_back(r);
    }
  std::stable_sort(rows.begin(), rows.end(), [](const OrderScanRow& a, const OrderScanRow& b) { return a.aic < b.aic; });
  return rows;
}

namespace {
/// The free coefficients of a structure, packed as [a | b | c | d | f].
struct Layout {
  int na, nb, nc, nd, nf, nk;
  int size() const { return na + nb + nc + nd + nf; }
};

void unpack(const Layout& L, const Eigen::VectorXd& th, PolyModel& m) {
  int k = 0;
  auto monic = [&](int n) {
    Eigen::VectorXd p = Eigen::VectorXd::Ones(n + 1);
    p.tail(n) = th.segment(k, n);
    k += n;
    return p;
  };
  m.A = monic(L.na);
  m.B = Eigen::VectorXd::Zero(L.nk + L.nb);
  m.B.tail(L.nb) = th.segment(k, L.nb);
  k += L.nb;
  m.C = monic(L.nc);
  m.D = monic(L.nd);
  m.F = monic(L.nf);
}

Eigen::VectorXd pack(const Layout& L, const PolyModel& m) {
  Eigen::VectorXd th(L.size());
  int k = 0;
  auto put = [&](const Eigen::VectorXd& p, int from, int n) {
    th.segment(k, n) = p.segment(from, n);
    k += n;
  };
  put(m.A, 1, L.na);
  put(m.B, L.nk, L.nb);
  put(m.C, 1, L.nc);
  put(m.D, 1, L.nd);
  put(m.F, 1, L.nf);
  return th;
}

/// e = D/C (A y - B/F u): the one-step residuals of the general model.
Eigen::VectorXd residual(const PolyModel& m, const IdData& d) {
  const Eigen::VectorXd w = filter(m.A, Eigen::VectorXd::Ones(1), d.y) - filter(m.B, m.F, d.u);
  return filter(m.D, m.C, w);
}

void keepStable(PolyModel& m) {
  m.C = stabilise(m.C);
  m.D = stabilise(m.D);
  m.F = stabilise(m.F);
}
}  // namespace

PolyModel fitPem(const IdData& d, Structure s, const Orders& o, const PemOptions& opt, PemReport* report) {
  Layout L{0, o.nb, 0, 0, 0, o.nk};
  checkOrder(o.nb, 1, "nb");
  checkOrder(o.nk, 0, "nk");
  PolyModel m;
  switch (s) {
    case Structure::Arx: return fitArx(d, o.na, o.nb, o.nk);
    case Structure::Armax:
      checkOrder(o.na, 1, "na");
      checkOrder(o.nc, 1, "nc");
      L.na = o.na;
      L.nc = o.nc;
      m = fitArx(d, o.na, o.nb, o.nk);
      m.C = Eigen::VectorXd::Zero(o.nc + 1);
      m.C[0] = 1;
      break;
    case Structure::Oe:
      checkOrder(o.nf, 1, "nf");
      L.nf = o.nf;
      m = fitArx(d, o.nf, o.nb, o.nk);
      m.F = stabilise(m.A);
      m.A = Eigen::VectorXd::Ones(1);
      break;
    case Structure::Bj: {
      checkOrder(o.nf, 1, "nf");
      checkOrder(o.nc, 0, "nc");
      checkOrder(o.nd, 0, "nd");
      Orders oe = o;
      m = fitPem(d, Structure::Oe, oe, opt, nullptr);
      L.nc = o.nc;
      L.nd = o.nd;
      L.nf = o.nf;
      m.C = Eigen::VectorXd::Zero(o.nc + 1);
      m.C[0] = 1;
      m.D = Eigen::VectorXd::Zero(o.nd + 1);
      m.D[0] = 1;
      break;
    }
  }
  checkData(d, 2 * L.size() + o.nk + o.nb + 10);
  m.structure = s;
  m.dt = d.dt;
  m.nk = o.nk;

  // Levenberg-Marquardt on the stacked residuals, forward-difference Jacobian.
  Eigen::VectorXd th = pack(L, m);
  Eigen::VectorXd e = residual(m, d);
  double V = e.squaredNorm();
  PemReport rep;
  rep.initialLoss = V / static_cast<double>(e.size());
  double lambda = 1e-3;
  const Eigen::Index N = e.size();
  Eigen::MatrixXd J(N, L.size());
  for (int it = 0; it < opt.maxIterations; ++it) {
    if (opt.cancel && opt.cancel->load()) {
      rep.cancelled = true;
      break;
    }
    for (int k = 0; k < L.size(); ++k) {
      const double h = 1e-7 * std::max(1.0, std::abs(th[k]));
      Eigen::VectorXd tp = th;
      tp[k] += h;
      PolyModel mp = m;
      unpack(L, tp, mp);
      J.col(k) = (residual(mp, d) - e) / h;
    }
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * e;
    bool improved = false;
    for (int tries = 0; tries < 12; ++tries) {
      Eigen::MatrixXd Hd = H;
      Hd.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
      const Eigen::VectorXd step = Hd.ldlt().solve(-g);
      PolyModel cand = m;
      unpack(L, th + step, cand);
      keepStable(cand);
      const Eigen::VectorXd ec = residual(cand, d);
      const double Vc = ec.squaredNorm();
      if (std::isfinite(Vc) && Vc < V) {
        const double rel = (V - Vc) / std::max(V, 1e-300);
        m = cand;
        th = pack(L, m);
        e = ec;
        V = Vc;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
        rep.converged = rel < opt.tolerance;
        break;
      }
      lambda *= 4;
    }
    rep.iterations = it + 1;
    if (opt.progress) opt.progress(it + 1, V / static_cast<double>(N));
    if (!improved) {
      rep.converged = true;  // no step lowers the loss: a minimum
      break;
    }
    if (rep.converged) break;
  }
  rep.finalLoss = V / static_cast<double>(N);
  m.loss = rep.finalLoss;
  m.fitPercent = fitPercent(d.y, m.simulate(d.u, d.y));
  if (report) *report = rep;
  return m;
}

PolyModel fitModel(const IdData& d, Structure s, const Orders& o, const PemOptions& opt, PemReport* report) {
  if (s == Structure::Arx) return fitArx(d, o.na, o.nb, o.nk);
  return fitPem(d, s, o, opt, report);
}

}  // namespace wb::ident
