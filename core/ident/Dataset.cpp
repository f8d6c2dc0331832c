// SPDX-License-Identifier: Apache-2.0
#include "ident/Dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace wb::ident {

namespace {
std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::size_t findColumn(const std::vector<std::string>& header, const std::string& want, const std::string& path) {
  const auto it = std::find(header.begin(), header.end(), want);
  if (it != header.end()) return static_cast<std::size_t>(it - header.begin());
  char* end = nullptr;
  const long idx = std::strtol(want.c_str(), &end, 10);
  if (!want.empty() && *end == 0 && idx >= 0 && static_cast<std::size_t>(idx) < header.size())
    return static_cast<std::size_t>(idx);
  std::string names;
  for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
  throw DataError(path + ": no column '" + want + "' (columns: " + names + ")");
}
}  // namespace

LoadedData loadCsv(const std::string& path, const std::string& time, const std::string& input, const std::string& output) {
  std::ifstream in(path);
  if (!in) throw DataError(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw DataError(path + ": empty file");
  const auto header = splitLine(line);
  const std::size_t ct = findColumn(header, time, path), cu = findColumn(header, input, path),
                    cy = findColumn(header, output, path);
  std::vector<double> t, u, y;
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line == "\r") continue;
    const auto cells = splitLine(line);
    auto value = [&](std::size_t c) {
      if (c >= cells.size() || cells[c].empty())
        throw DataError(path + ":" + std::to_string(lineNo) + ": column '" + header[c] + "' has no value");
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (*end != 0 || !std::isfinite(v))
        throw DataError(path + ":" + std::to_string(lineNo) + ": column '" + header[c] + "': '" + cells[c] +
                        "' is not a finite number");
      return v;
    };
    const double tv = value(ct);
    if (!t.empty() && !(tv > t.back()))
      throw DataError(path + ":" + std::to_string(lineNo) + ": column '" + header[ct] + "': time " + cells[ct] +
                      " is not after " + std::to_string(t.back()));
    t.push_back(tv);
    u.push_back(value(cu));
    y.push_back(value(cy));
  }
  if (t.size() < 10) throw DataError(path + ": " + std::to_string(t.size()) + " rows are too few to identify from");
  LoadedData out;
  // The median step is the sample time; a spread beyond 1 % of it means resampling.
  std::vector<double> steps;
  for (std::size_t i = 1; i < t.size(); ++i) steps.push_back(t[i] - t[i - 1]);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double dt = sorted[sorted.size() / 2];
  const auto [mn, mx] = std::minmax_element(steps.begin(), steps.end());
  out.data.dt = dt;
  if (*mx - *mn > 0.01 * dt) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: the time steps range from %.6g to %.6g s; resampled to %.6g s by linear interpolation",
                  path.c_str(), *mn, *mx, dt);
    out.warnings.push_back(buf);
    // A wild time value (a gap of years in 3.5 ms data) would resample into more samples
    // than memory holds: refused, naming the sizes, far above any honest resampling.
    const double samples = std::floor((t.back() - t.front()) / dt) + 1;
    const double most = std::max(2e6, 20.0 * static_cast<double>(t.size()));
    if (!(samples <= most))
      throw DataError(path + ": the time column spans " + std::to_string(t.back() - t.front()) + " s at a step of " +
                      std::to_string(dt) + " s: resampling would make " + std::to_string(samples) + " samples from " +
                      std::to_string(t.size()) + " rows (a wrong time value?)");
    const auto n = static_cast<std::size_t>(samples);
    std::vector<double> tr(n), ur(n), yr(n);
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ti = t.front() + static_cast<double>(i) * dt;
      while (j + 2 < t.size() && t[j + 1] < ti) ++j;
      const double a = std::clamp((ti - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
      tr[i] = ti;
      ur[i] = u[j] + a * (u[j + 1] - u[j]);
      yr[i] = y[j] + a * (y[j + 1] - y[j]);
    }
    t = tr;
    u = ur;
    y = yr;
  }
  out.t = t;
  out.data.u = Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
  out.data.y = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  return out;
}

IdData detrend(const IdData& d, Detrend how, double* u0, double* y0) {
  IdData o = d;
  double mu = 0, my = 0;
  if (how == Detrend::Mean || how == Detrend::Linear) {
    mu = d.u.mean();
    my = d.y.mean();
    o.u.array() -= mu;
    o.y.array() -= my;
  }
  if (how == Detrend::Linear) {
    const Eigen::Index n = d.y.size();
    const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
    o.u -= s * (s.dot(o.u) / s.squaredNorm());
    o.y -= s * (s.dot(o.y) / s.squaredNorm());
  }
  if (u0) *u0 = mu;
  if (y0) *y0 = my;
  return o;
}

std::pair<IdData, IdData> split(const IdData& d, double fraction) {
  if (!(fraction > 0 && fraction < 1)) throw DataError("split: the training share must be between 0 and 1");
  const Eigen::Index n = d.y.size(), k = static_cast<Eigen::Index>(std::floor(fraction * static_cast<double>(n)));
  IdData a{d.u.head(k), d.y.head(k), d.dt}, b{d.u.tail(n - k), d.y.tail(n - k), d.dt};
  return {a, b};
}

}  // namespace wb::ident
