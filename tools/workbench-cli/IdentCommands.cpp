// SPDX-License-Identifier: Apache-2.0
#include "IdentCommands.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "ident/Dataset.hpp"
#include "ident/Estimation.hpp"
#include "ident/Excitation.hpp"
#include "ident/NeuralModel.hpp"
#include "ident/PhysicalIdentification.hpp"
#include "ident/Polynomial.hpp"
#include "ident/Validation.hpp"
#include "ident/Workflow.hpp"

namespace wb::cli {
namespace {

using nlohmann::json;

struct IdentifyArgs {
  std::string data, time = "t_s", input, output, model = "arx", validation, save, orderScan, detrend = "mean";
  int na = 2, nb = 2, nc = 1, nd = 1, nf = 2, nk = 1, epochs = 300;
  double split = 0.7;
  std::string hidden = "32,32";
};

/// "na=1..4,nb=1..4" -> ranges.
void parseScan(const std::string& text, int& naLo, int& naHi, int& nbLo, int& nbHi) {
  naLo = naHi = nbLo = nbHi = -1;
  std::istringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    const auto eq = part.find('='), dots = part.find("..");
    if (eq == std::string::npos || dots == std::string::npos || dots < eq)
      throw UsageError("--order-scan: '" + part + "' is not na=LO..HI or nb=LO..HI");
    const std::string key = part.substr(0, eq);
    int lo = 0, hi = 0;
    try {
      lo = std::stoi(part.substr(eq + 1, dots - eq - 1));
      hi = std::stoi(part.substr(dots + 2));
    } catch (const std::exception&) {
      throw UsageError("--order-scan: '" + part + "' is not na=LO..HI or nb=LO..HI");
    }
    if (lo > hi || lo < 0 || hi > 20) throw UsageError("--order-scan: '" + part + "' wants 0 <= LO <= HI <= 20");
    if (key == "na") naLo = lo, naHi = hi;
    else if (key == "nb") nbLo = std::max(1, lo), nbHi = hi;
    else throw UsageError("--order-scan: '" + key + "' is not na or nb");
  }
  if (naLo < 0 || nbLo < 0) throw UsageError("--order-scan: give both na=LO..HI and nb=LO..HI");
}

void runIdentify(const Output& out, const IdentifyArgs& a) {
  ident::Detrend how;
  if (!ident::parseDetrend(a.detrend, how)) throw UsageError("--detrend: '" + a.detrend + "' is not none, mean or linear");
  if (a.validation.empty() && !(a.split > 0.1 && a.split < 0.95))
    throw UsageError("--split: the training share must be in (0.1, 0.95)");
  ident::PreparedData d;
  try {
    const ident::LoadedData loaded = ident::loadCsv(a.data, a.time, a.input, a.output);
    ident::LoadedData check;
    if (!a.validation.empty()) check = ident::loadCsv(a.validation, a.time, a.input, a.output);
    d = ident::prepareData(loaded, a.validation.empty() ? nullptr : &check, a.split, how);
  } catch (const ident::DataError& e) {
    throw UsageError(e.what());
  }
  const json warnings = d.warnings;
  std::ostringstream t;
  t << std::fixed << std::setprecision(2);
  for (const auto& w : d.warnings) t << "warning: " << w << "\n";

  if (!a.orderScan.empty()) {
    int naLo, naHi, nbLo, nbHi;
    parseScan(a.orderScan, naLo, naHi, nbLo, nbHi);
    std::vector<ident::ScannedOrder> rows;
    try {
      rows = ident::orderScan(d, naLo, naHi, nbLo, nbHi, a.nk);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    json table = json::array();
    t << "  na  nb  nk   params        loss         AIC         FPE   validation fit %\n";
    for (const auto& s : rows) {
      const ident::OrderScanRow& r = s.row;
      table.push_back({{"na", r.na},
                       {"nb", r.nb},
                       {"nk", r.nk},
                       {"parameters", r.parameters},
                       {"loss", r.loss},
                       {"aic", r.aic},
                       {"fpe", r.fpe},
                       {"stable", s.stable},
                       {"validation_fit_percent", s.stable ? json(s.validationFitPercent) : json(nullptr)}});
      char line[160];
      if (s.stable)
        std::snprintf(line, sizeof line, "%4d%4d%4d%9d%12.4e%12.1f%12.4e%19.2f\n", r.na, r.nb, r.nk, r.parameters, r.loss, r.aic,
                      r.fpe, s.validationFitPercent);
      else
        std::snprintf(line, sizeof line, "%4d%4d%4d%9d%12.4e%12.1f%12.4e%19s\n", r.na, r.nb, r.nk, r.parameters, r.loss, r.aic,
                      r.fpe, "unstable A");
      t << line;
    }
    emit(out, {{"command", "identify"}, {"order_scan", table}, {"samples", d.train.y.size()}, {"warnings", warnings}}, t.str());
    return;
  }

  ident::ModelSpec spec;
  spec.structure = a.model;
  spec.orders.na = a.na;
  spec.orders.nb = a.nb;
  spec.orders.nc = a.nc;
  spec.orders.nd = a.nd;
  spec.orders.nf = a.nf;
  spec.orders.nk = a.nk;
  spec.neural.epochs = a.epochs;
  ident::Structure structure;
  if (a.model != "nn" && !ident::parseStructure(a.model, structure))
    throw UsageError("--model: '" + a.model + "' is not arx, armax, oe, bj or nn");
  ident::FittedModel m;
  try {
    if (a.model == "nn") spec.neural.hidden = ident::parseHiddenLayers(a.hidden);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--hidden: ") + e.what());
  }
  try {
    m = ident::identify(d, spec);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const ident::Evaluation ev = ident::evaluate(m, d);
  const ident::Validation& v = ev.validation;
  json result = {{"model", ident::toJson(m)},
                 {"fit_percent", ev.trainFitPercent},
                 {"validation_fit_percent", v.fitPercent},
                 {"one_step_fit_percent", v.oneStepFitPercent}};
  if (m.neural) {
    const ident::NeuralModel& nn = *m.neural;
    result["epochs_run"] = nn.trainLoss.size();
    result["best_epoch"] = nn.bestEpoch;
    t << "neural model " << a.hidden << ": " << nn.trainLoss.size() << " epochs (best " << nn.bestEpoch << "), fit "
      << ev.trainFitPercent << " %, validation fit " << v.fitPercent << " %, one-step " << v.oneStepFitPercent << " %\n";
  } else {
    const ident::PolyModel& p = *m.poly;
    result["residuals"] = {{"bound_99", v.correlations.bound},
                           {"auto_outside_share", v.correlations.autoOutside()},
                           {"cross_outside_share", v.correlations.crossOutside()},
                           {"auto", v.correlations.auto_},
                           {"cross", v.correlations.cross}};
    result["iterations"] = m.iterations;
    t << ident::structureName(p.structure) << " (na " << p.orders().na << ", nb " << p.orders().nb << ", nc " << p.orders().nc
      << ", nd " << p.orders().nd << ", nf " << p.orders().nf << ", nk " << p.nk << "): fit " << ev.trainFitPercent
      << " %, validation fit " << v.fitPercent << " %, one-step " << v.oneStepFitPercent
      << " %; residuals outside the 99 % bound: " << v.correlations.autoOutside() * 100 << " % (auto), "
      << v.correlations.crossOutside() * 100 << " % (with the input)\n";
    auto poly = [&](const char* name, const Eigen::VectorXd& c) {
      t << "  " << name << " =";
      for (Eigen::Index k = 0; k < c.size(); ++k) t << " " << std::setprecision(6) << c[k];
      t << std::setprecision(2) << "\n";
    };
    poly("A", p.A);
    poly("B", p.B);
    if (p.C.size() > 1) poly("C", p.C);
    if (p.D.size() > 1) poly("D", p.D);
    if (p.F.size() > 1) poly("F", p.F);
  }
  if (!a.save.empty()) {
    try {
      ident::saveModel(m, a.save);
    } catch (const ident::DataError& e) {
      throw UsageError(std::string("--save: ") + e.what());
    }
  }
  result["command"] = "identify";
  result["samples"] = {{"train", d.train.y.size()}, {"validation", d.check.y.size()}};
  result["warnings"] = warnings;
  if (!a.save.empty()) t << "saved to " << a.save << "\n";
  emit(out, result, t.str());
}

struct ExciteArgs {
  std::string robot = "rv2f", signal = "square", out, start;
  int axis = 1;
  double amplitude = 0.2, period = 2.0, bitTime = 0.1, f0 = 0.2, f1 = 5, duration = 10, periodMs = 3.5, stepAt = 0.5;
  unsigned seed = 1;
};

void runExcite(const Output& out, const ExciteArgs& a) {
  const model::RobotModel m = loadRobotOrThrow(a.robot);
  ident::ExcitationOptions o;
  if (!ident::parseSignal(a.signal, o.signal))
    throw UsageError("--signal: '" + a.signal + "' is not step, square, prbs or chirp");
  o.amplitude = a.amplitude;
  o.period = a.period;
  o.bitTime = a.bitTime;
  o.f0 = a.f0;
  o.f1 = a.f1;
  o.duration = a.duration;
  o.stepAt = a.stepAt;
  o.seed = a.seed;
  Eigen::VectorXd start;
  if (!a.start.empty()) start = parseJoints(m, a.start, "--start");
  ident::ExcitationRun r;
  try {
    r = ident::runExcitation(m, a.axis, o, a.periodMs * 1e-3, start);
    ident::writeExcitationCsv(r, a.axis, a.out);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--out: ") + e.what());
  }
  const std::string n = std::to_string(a.axis);
  std::ostringstream t;
  t << ident::signalName(o.signal) << " on axis " << a.axis << " of the " << m.name << ": " << r.t.size() << " samples at "
    << a.periodMs << " ms written to " << a.out << " (columns t_s, q_cmd" << n << "_rad, q" << n << "_rad, qd" << n
    << "_rad_per_s)\n";
  for (const auto& w : r.warnings) t << "warning: " << w << "\n";
  emit(out,
       {{"command", "excite"},
        {"robot", m.name},
        {"axis", a.axis},
        {"signal", ident::signalName(o.signal)},
        {"samples", r.t.size()},
        {"dt", r.dt},
        {"file", a.out},
        {"columns", {"t_s", "q_cmd" + n + "_rad", "q" + n + "_rad", "qd" + n + "_rad_per_s"}},
        {"warnings", r.warnings}},
       t.str());
}

struct PhysicalArgs {
  std::string robot = "rv2f";
  bool actuation = false;
  double duration = 20, noise = 0.0;
  unsigned seed = 1;
};

void runPhysical(const Output& out, const PhysicalArgs& a) {
  const model::RobotModel m = loadRobotOrThrow(a.robot);
  ident::PhysicalOptions o;
  o.actuation = a.actuation;
  o.duration = a.duration;
  o.torqueNoise = a.noise;
  o.seed = a.seed;
  ident::PhysicalResult r;
  try {
    r = ident::identifyPhysical(m, o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  json base = json::array();
  std::ostringstream t;
  t << m.name << ": " << r.baseParameters << " base parameters of " << r.parameters << " (" << r.samples
    << " samples of a Fourier excitation), condition number " << std::setprecision(3) << r.conditionNumber << "\n";
  t << "validation: torque error RMS " << r.validationErrorRms << " N m of " << r.validationTorqueRms
    << " N m; largest base-parameter error " << 100 * r.largestRelativeError << " %\n";
  t << std::left << std::setw(36) << "base parameter" << std::right << std::setw(14) << "identified" << std::setw(14)
    << "robot file"
    << "\n";
  for (int k = 0; k < r.baseParameters; ++k) {
    base.push_back(
        {{"name", r.baseNames[static_cast<std::size_t>(k)]}, {"identified", r.estimated[k]}, {"from_file", r.fromFile[k]}});
    t << std::left << std::setw(36) << r.baseNames[static_cast<std::size_t>(k)] << std::right << std::setw(14) << r.estimated[k]
      << std::setw(14) << r.fromFile[k] << "\n";
  }
  emit(out,
       {{"command", "identify-dynamics"},
        {"robot", m.name},
        {"parameters", r.parameters},
        {"base_parameters", r.baseParameters},
        {"samples", r.samples},
        {"condition_number", r.conditionNumber},
        {"validation_torque_rms", r.validationTorqueRms},
        {"validation_error_rms", r.validationErrorRms},
        {"largest_relative_error", r.largestRelativeError},
        {"base", base}},
       t.str());
}

}  // namespace

link::AxisResponse loadAxisModel(const std::string& spec, const std::string& option) {
  const auto eq = spec.find('=');
  int axis = 0;
  try {
    axis = eq == std::string::npos ? 0 : std::stoi(spec.substr(0, eq));
  } catch (const std::exception&) {
    axis = 0;
  }
  if (axis < 1) throw UsageError(option + ": '" + spec + "' is not N=MODEL.json (N the axis, from 1)");
  try {
    return ident::loadAxisModelFile(spec.substr(eq + 1), axis - 1);
  } catch (const std::exception& e) {
    throw UsageError(option + ": " + e.what());
  }
}

void addIdentCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  auto a = std::make_shared<IdentifyArgs>();
  CLI::App* id = app.add_subcommand(
      "identify",
      "Identify one axis from a CSV: ARX (least squares), ARMAX, OE, Box-Jenkins (prediction-error\n"
      "minimisation) or the neural model; validation on the rest of the data or a separate file.\n"
      "Polynomials are in q^-1 with a leading 1 for the monic ones; B holds nk leading zeros.");
  id->add_option("--data", a->data, "CSV with a header row (the recorder's, `excite`'s, or yours)")->required();
  id->add_option("--time", a->time, "time column [s] (name or 0-based index)")->capture_default_str();
  id->add_option("--input", a->input, "input column (e.g. q_cmd1_rad)")->required();
  id->add_option("--output", a->output, "output column (e.g. q1_rad)")->required();
  id->add_option("--model", a->model, "arx, armax, oe, bj or nn")->capture_default_str();
  id->add_option("--na", a->na, "order of A (arx, armax)")->capture_default_str();
  id->add_option("--nb", a->nb, "coefficients of B")->capture_default_str();
  id->add_option("--nc", a->nc, "order of C (armax, bj)")->capture_default_str();
  id->add_option("--nd", a->nd, "order of D (bj)")->capture_default_str();
  id->add_option("--nf", a->nf, "order of F (oe, bj)")->capture_default_str();
  id->add_option("--nk", a->nk, "input delay [samples]")->capture_default_str();
  id->add_option("--validation", a->validation, "a separate validation CSV (same columns); default: the data's last 30 %");
  id->add_option("--split", a->split, "training share of --data when no --validation is given")->capture_default_str();
  id->add_option("--detrend", a->detrend, "none, mean or linear (the means are kept as the model's u0, y0)")
      ->capture_default_str();
  id->add_option("--order-scan", a->orderScan, "na=LO..HI,nb=LO..HI: ARX for each, AIC/FPE table (best first)");
  id->add_option("--epochs", a->epochs, "nn: at most this many epochs (early stopping)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  id->add_option("--hidden", a->hidden, "nn: hidden layer sizes")->capture_default_str();
  id->add_option("--save", a->save, "write the model (JSON) here");
  id->callback([&out, &action, a] { action = [&out, a] { runIdentify(out, *a); }; });

  auto ph = std::make_shared<PhysicalArgs>();
  CLI::App* pd = app.add_subcommand(
      "identify-dynamics",
      "Identify the rigid-body model's base parameters (inertial; with --actuation also armature and\n"
      "friction) from a simulated multi-axis excitation, against the robot file's values");
  pd->add_option("--robot", ph->robot, "shipped robot or robot file")->capture_default_str();
  pd->add_flag("--actuation", ph->actuation, "also the motors' armature and the friction (needs motor data)");
  pd->add_option("--duration", ph->duration, "excitation [s]")->capture_default_str()->check(CLI::Range(1.0, 600.0));
  pd->add_option("--noise", ph->noise, "torque measurement noise, std dev [N m]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  pd->add_option("--seed", ph->seed, "excitation's random coefficients")->capture_default_str();
  pd->callback([&out, &action, ph] { action = [&out, ph] { runPhysical(out, *ph); }; });

  auto e = std::make_shared<ExciteArgs>();
  CLI::App* ex = app.add_subcommand("excite",
                                    "Excite one axis of the simulated robot (its controller closing the loop) and record it");
  ex->add_option("--robot", e->robot, "shipped robot or robot file")->capture_default_str();
  ex->add_option("--axis", e->axis, "axis, from 1")->capture_default_str();
  ex->add_option("--signal", e->signal, "step, square, prbs or chirp")->capture_default_str();
  ex->add_option("--amplitude", e->amplitude, "about the start position [rad or m]")->capture_default_str();
  ex->add_option("--period", e->period, "square wave's period [s]")->capture_default_str();
  ex->add_option("--bit-time", e->bitTime, "PRBS bit time [s]")->capture_default_str();
  ex->add_option("--f0", e->f0, "chirp's start frequency [Hz]")->capture_default_str();
  ex->add_option("--f1", e->f1, "chirp's end frequency [Hz]")->capture_default_str();
  ex->add_option("--step-at", e->stepAt, "step's time [s]")->capture_default_str();
  ex->add_option("--duration", e->duration, "[s]")->capture_default_str();
  ex->add_option("--period-ms", e->periodMs, "controller period [ms]")->capture_default_str()->check(CLI::Range(0.2, 100.0));
  ex->add_option("--seed", e->seed, "PRBS register's start")->capture_default_str();
  ex->add_option("--start", e->start, "start pose q1,...,qn [rad] (default: ready)");
  ex->add_option("--out", e->out, "CSV to write")->required();
  ex->callback([&out, &action, e] { action = [&out, e] { runExcite(out, *e); }; });
}

}  // namespace wb::cli
