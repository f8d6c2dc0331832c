// SPDX-License-Identifier: Apache-2.0
#include "trajectory/JointMove.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "trajectory/Knots.hpp"

namespace wb::trajectory {

double moveDuration(const model::RobotModel& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double speedScale,
                    double minDuration) {
  double T = minDuration;
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.joints[static_cast<std::size_t>(i)].limits;
    const double d = std::abs(b[i] - a[i]);
    if (l.velocity > 0) T = std::max(T, 1.875 * d / (speedScale * l.velocity));
    if (l.acceleration > 0) T = std::max(T, std::sqrt(5.7735 * d / (speedScale * l.acceleration)));
  }
  return T;
}

namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

std::unique_ptr<JointTrajectory> jointMove(const model::RobotModel& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                           double speedScale) {
  if (a.size() != m.dof() || b.size() != m.dof())
    throw TrajectoryError("move: expected " + std::to_string(m.dof()) + " joint values");
  const int bad = m.firstJointOutsideLimits(b);
  if (bad >= 0)
    throw TrajectoryError("move: target of joint " + m.joints[static_cast<std::size_t>(bad)].name + " (" + fmt(b[bad]) +
                          ") is outside its limits [" + fmt(m.joints[static_cast<std::size_t>(bad)].limits.min) + ", " +
                          fmt(m.joints[static_cast<std::size_t>(bad)].limits.max) + "]");
  if (!(speedScale > 0 && speedScale <= 1)) throw TrajectoryError("move: speed scale must be in (0, 1]");
  Knots k;
  k.t = {0.0, moveDuration(m, a, b, speedScale)};
  k.q = {a, b};
  k.qd = k.qdd = {Eigen::VectorXd::Zero(m.dof()), Eigen::VectorXd::Zero(m.dof())};
  return approximate(Method::Ptp5, k);
}

std::unique_ptr<JointTrajectory> parseJointPath(const std::string& text, const std::string& origin, const model::RobotModel& m) {
  auto fail = [&](const std::string& field, const std::string& why) -> TrajectoryError {
    return TrajectoryError(origin + ": " + field + ": " + why);
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers beyond a double
    throw fail("$", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) throw fail("$", "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "format" && it.key() != "angle_unit" && it.key() != "method" && it.key() != "points")
      throw fail("$." + it.key(), "unknown field (format, angle_unit, method, points)");
  if (!j.contains("format") || j["format"] != "wb-joint-path/1") throw fail("$.format", "expected \"wb-joint-path/1\"");
  if (j.contains("angle_unit") && !j["angle_unit"].is_string()) throw fail("$.angle_unit", "expected \"rad\" or \"deg\"");
  const std::string unit = j.value("angle_unit", "rad");
  if (unit != "rad" && unit != "deg") throw fail("$.angle_unit", "expected \"rad\" or \"deg\"");
  Method method = Method::Spline3;
  if (j.contains("method") && (!j["method"].is_string() || !parseMethod(j["method"].get<std::string>(), method)))
    throw fail("$.method", "unknown method (ptp3, ptp5, spline3, spline5, bspline2)");
  if (!j.contains("points") || !j["points"].is_array() || j["points"].size() < 2)
    throw fail("$.points", "expected an array of at least 2 points");
  Knots k;
  const int n = m.dof();
  for (std::size_t p = 0; p < j["points"].size(); ++p) {
    const auto& pt = j["points"][p];
    const std::string where = "$.points[" + std::to_string(p) + "]";
    if (!pt.is_object() || !pt.contains("t") || !pt["t"].is_number() || !pt.contains("q") || !pt["q"].is_array())
      throw fail(where, "expected {\"t\": seconds, \"q\": [...]}");
    if (static_cast<int>(pt["q"].size()) != n)
      throw fail(where + ".q",
                 std::to_string(pt["q"].size()) + " values, the robot " + m.name + " has " + std::to_string(n) + " joints");
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      if (!pt["q"][static_cast<std::size_t>(i)].is_number()) throw fail(where + ".q[" + std::to_string(i) + "]", "not a number");
      const double v = pt["q"][static_cast<std::size_t>(i)].get<double>();
      q[i] = (unit == "deg" && m.joints[static_cast<std::size_t>(i)].revolute()) ? v * M_PI / 180 : v;
    }
    const int bad = m.firstJointOutsideLimits(q);
    if (bad >= 0)
      throw fail(where + ".q[" + std::to_string(bad) + "]",
                 "outside the limits of joint " + m.joints[static_cast<std::size_t>(bad)].name);
    const double t = pt["t"].get<double>();
    if (!std::isfinite(t) || (!k.t.empty() && !(t > k.t.back()))) throw fail(where + ".t", "times must increase");
    k.t.push_back(t);
    k.q.push_back(q);
    k.qd.push_back(Eigen::VectorXd::Zero(n));
    k.qdd.push_back(Eigen::VectorXd::Zero(n));
  }
  if (method == Method::Spline5) throw fail("$.method", "spline5 needs knot velocities; use spline3 or ptp5 for joint paths");
  return approximate(method, k);
}

std::unique_ptr<JointTrajectory> loadJointPath(const std::string& path, const model::RobotModel& m) {
  std::ifstream f(path);
  if (!f) throw TrajectoryError(path + ": cannot open the joint path file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseJointPath(ss.str(), path, m);
}

}  // namespace wb::trajectory
