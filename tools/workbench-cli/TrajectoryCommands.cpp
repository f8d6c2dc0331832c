// SPDX-License-Identifier: Apache-2.0
#include "TrajectoryCommands.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "trajectory/Study.hpp"

namespace wb::cli {
namespace {

using nlohmann::json;
namespace tr = wb::trajectory;

struct Args {
  std::string robot = "rv2f", preset, path, start, end, centre, u, v, method = "spline3", placement, csv, seed;
  // NaN: not given on the command line (the preset's value stays).
  double a = std::nan(""), b = std::nan(""), pitch = std::nan(""), duration = std::nan("");
  int knots = 0, samples = 1001;
  bool compare = false;
};

Eigen::Vector3d vec3(const std::string& text, const std::string& what) {
  const Eigen::VectorXd v = parseList(text, what);
  if (v.size() != 3) throw UsageError(what + ": expected x,y,z (3 values) [m], got " + std::to_string(v.size()));
  return v;
}

json rows(const std::vector<Eigen::VectorXd>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back(vectorToJson(x));
  return a;
}
json rows3(const std::vector<Eigen::Vector3d>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back({x.x(), x.y(), x.z()});
  return a;
}
json violationsJson(const tr::Sampled& s) {
  json a = json::array();
  for (const auto& v : s.violations)
    a.push_back({{"joint", v.jointName}, {"kind", v.kind}, {"time", v.time}, {"value", v.value}, {"limit", v.limit}});
  return a;
}

void run(const Output& out, const Args& a) {
  const model::RobotModel m = loadRobotOrThrow(a.robot);
  tr::PathSpec spec;
  int knots = 11;
  tr::KnotPlacement placement = tr::KnotPlacement::Time;
  std::string source;
  if (!a.preset.empty()) {
    try {
      const tr::Preset p = tr::loadPreset(a.preset, m.name);
      spec = p.path, knots = p.knots, placement = p.placement, source = p.file;
    } catch (const tr::TrajectoryError& e) {
      throw UsageError(std::string("--preset: ") + e.what());
    }
  } else if (a.path.empty()) {
    throw UsageError("give --preset NAME or --path line|helix|ellipse with its options");
  }
  if (!a.path.empty()) spec.type = a.path;
  if (!a.start.empty()) spec.start = vec3(a.start, "--start");
  if (!a.end.empty()) spec.end = vec3(a.end, "--end");
  if (!a.centre.empty()) spec.centre = vec3(a.centre, "--centre");
  if (!a.u.empty()) spec.u = vec3(a.u, "--u");
  if (!a.v.empty()) spec.v = vec3(a.v, "--v");
  if (!std::isnan(a.a)) spec.a = a.a;
  if (!std::isnan(a.b)) spec.b = a.b;
  if (!std::isnan(a.pitch)) spec.pitch = a.pitch;
  if (!std::isnan(a.duration)) spec.duration = a.duration;
  if (a.knots) knots = a.knots;
  if (!a.placement.empty() && !tr::parsePlacement(a.placement, placement))
    throw UsageError("--knot-placement: '" + a.placement + "' is not time or curvature");
  if (knots < 2) throw UsageError("--knots: need at least 2, got " + std::to_string(knots));
  if (a.samples < 2) throw UsageError("--samples: need at least 2, got " + std::to_string(a.samples));
  std::vector<tr::Method> methods;
  if (a.compare) {
    methods = tr::allMethods();
  } else {
    tr::Method meth;
    if (!tr::parseMethod(a.method, meth))
      throw UsageError("--method: '" + a.method + "' is not one of ptp3, ptp5, spline3, spline5, bspline2");
    methods = {meth};
  }
  const Eigen::VectorXd seed = a.seed.empty() ? m.homeConfiguration() : parseJoints(m, a.seed, "--seed");
  tr::StudyRequest req;
  req.path = spec, req.knots = knots, req.placement = placement, req.methods = methods, req.samples = a.samples;
  tr::StudyResult study;
  try {
    study = tr::runStudy(m, req, seed);
  } catch (const tr::TrajectoryError& e) {
    throw UsageError(e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("path: ") + e.what());
  }
  const tr::CartesianPath* path = study.path.get();
  const tr::Knots& k = study.knots;
  json warnings = json::array();
  for (const auto& w : study.warnings) {
    warnings.push_back(w);
    std::cerr << "warning: " << w << "\n";
  }
  json knotsJson{{"t", k.t}, {"q", rows(k.q)}, {"x", rows3(k.x)}};

  json list = json::array();
  std::ostringstream text;
  text << m.name << ", " << path->kind() << ", " << knots << " knots (" << tr::placementName(placement) << ")\n"
       << std::left << std::setw(10) << "method" << std::setw(14) << "max error" << std::setw(14) << "rms error" << std::setw(12)
       << "t of max"
       << "limit violations\n";
  for (const auto& entry : study.entries) {
    const tr::Method meth = entry.method;
    const tr::Sampled& s = entry.sampled;
    json item{{"method", tr::methodName(meth)},
              {"max_error", s.maxError},
              {"rms_error", s.rmsError},
              {"time_of_max", s.timeOfMax},
              {"violations", violationsJson(s)}};
    std::string viol;
    for (const auto& v : s.violations) {
      std::ostringstream os;
      os.precision(3);
      os << v.jointName << " " << v.kind << " " << v.value << ">" << v.limit << " at " << v.time << " s; ";
      viol += os.str();
    }
    text << std::setw(10) << tr::methodName(meth) << std::setw(14) << s.maxError << std::setw(14) << s.rmsError << std::setw(12)
         << s.timeOfMax << (viol.empty() ? "none" : viol) << "\n";
    if (!a.compare) {
      item["samples"] = {{"t", s.t},        {"q", rows(s.q)},         {"qd", rows(s.qd)}, {"qdd", rows(s.qdd)},
                         {"x", rows3(s.x)}, {"x_ref", rows3(s.xRef)}, {"error", s.error}};
      if (!a.csv.empty()) {
        std::ofstream f(a.csv);
        if (!f) throw UsageError("--csv: cannot write '" + a.csv + "'");
        f << "t [s]";
        for (const auto& j : m.joints) {
          const char* u = j.revolute() ? "rad" : "m";
          f << "," << j.name << " q [" << u << "]," << j.name << " qd [" << u << "/s]," << j.name << " qdd [" << u << "/s^2]";
        }
        f << ",x [m],y [m],z [m],x_ref [m],y_ref [m],z_ref [m],error [m]\n";
        f.precision(12);
        for (std::size_t i = 0; i < s.t.size(); ++i) {
          f << s.t[i];
          for (int j = 0; j < m.dof(); ++j) f << "," << s.q[i][j] << "," << s.qd[i][j] << "," << s.qdd[i][j];
          f << "," << s.x[i].x() << "," << s.x[i].y() << "," << s.x[i].z() << "," << s.xRef[i].x() << "," << s.xRef[i].y() << ","
            << s.xRef[i].z() << "," << s.error[i] << "\n";
        }
      }
    }
    list.push_back(item);
  }
  json j{{"robot", m.name},
         {"path", path->kind()},
         {"placement", tr::placementName(placement)},
         {"knots", knotsJson},
         {"warnings", warnings}};
  if (!source.empty()) j["preset"] = source;
  if (a.compare) {
    j["methods"] = list;
  } else {
    for (auto it = list[0].begin(); it != list[0].end(); ++it) j[it.key()] = it.value();
  }
  emit(out, j, text.str());
}

}  // namespace

void addTrajectoryCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  auto args = std::make_shared<Args>();
  auto* c = app.add_subcommand("trajectory", "Approximate a line/helix/ellipse path in joint space and measure the tool's error");
  c->add_option("--robot", args->robot, "shipped robot name or robot .json file")->capture_default_str();
  c->add_option("--preset", args->preset, "preset name (resources/presets: e.g. line, helix, ellipse) or file");
  c->add_option("--path", args->path, "path type: line, helix or ellipse (overrides the preset's)");
  c->add_option("--start", args->start, "line start x,y,z [m]");
  c->add_option("--end", args->end, "line end x,y,z [m]");
  c->add_option("--centre", args->centre, "helix / ellipse centre x,y,z [m]");
  c->add_option("--u", args->u, "ellipse direction U (orthonormalised with V)");
  c->add_option("--v", args->v, "ellipse direction V");
  c->add_option("--a", args->a, "helix radius a / ellipse semi-axis a [m]");
  c->add_option("--b", args->b, "helix radius b / ellipse semi-axis b [m]");
  c->add_option("--pitch", args->pitch, "helix rise per turn [m]");
  c->add_option("--duration", args->duration, "duration Tk [s]");
  c->add_option("--method", args->method, "ptp3, ptp5, spline3, spline5 or bspline2")->capture_default_str();
  c->add_option("--knots", args->knots, "number of knots (default: the preset's, else 11)");
  c->add_option("--knot-placement", args->placement, "time or curvature (default: the preset's, else time)");
  c->add_option("--samples", args->samples, "evaluation samples over the path")->capture_default_str();
  c->add_option("--seed", args->seed, "joint values the first knot's IK starts from (default: home)");
  c->add_flag("--compare", args->compare, "run every method on the same knots and print the table");
  c->add_option("--csv", args->csv, "write the samples (one method) to FILE with a header and units");
  c->callback([&out, &action, args] { action = [&out, args] { run(out, *args); }; });
}

}  // namespace wb::cli
