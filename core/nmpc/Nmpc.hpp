// SPDX-License-Identifier: Apache-2.0
#pragma once
// One NMPC step: measure -> predict over the horizon -> optimise -> the decision p to apply;
// the next step warm-starts from it (the horizon's decision is held, so shifting it is p
// itself). Two solvers on the same cost: Powell as the thesis runs it (from the measured
// joints, appendix D's settings) and Levenberg-Marquardt. Anytime under a time budget.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nmpc/LevenbergMarquardt.hpp"
#include "nmpc/NmpcCost.hpp"
#include "nmpc/Powell.hpp"

namespace wb::nmpc {

enum class Solver { Powell, LevenbergMarquardt };
const char* solverName(Solver s);  ///< "powell", "lm"
[[nodiscard]] bool parseSolver(const std::string& name, Solver& out);

struct NmpcOptions {
  Solver solver = Solver::Powell;
  Horizon horizon = Horizon::none();
  PlantModel plant = PlantModel::Servo;
  CostWeights weights;
  PowellSettings powell;
  LmSettings lm;
  double lookahead = 0.0;     ///< s ahead on the reference for appendix D's end point
  double budget = 0.0;        ///< s of wall time per step; 0: none (deterministic)
  double linkRadius = 0.03;   ///< m, the links' thickness for the spheres
  double pdBandwidth = 10.0;  ///< rad/s, the inner PD+ loop of a torque-driven arm
  int sphereCapacity = 0;     ///< room for spheres set on line (cameras), beyond those given
};

struct NmpcStep {
  int evaluations = 0, iterations = 0;
  bool stoppedByDeadline = false;
  double cost = 0;
  double seconds = 0;  ///< wall time of the step (informative; never asserted)
};

class Nmpc {
 public:
  /// Throws std::invalid_argument naming what is wrong with an option, box or sphere.
  Nmpc(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
       std::vector<JointBox> boxes, std::vector<Sphere> spheres, NmpcOptions opt);

  const NmpcOptions& options() const { return opt_; }
  const trajectory::JointTrajectory& reference() const { return *ref_; }
  NmpcCost& cost() { return cost_; }
  /// Forget the warm start (a new run).
  void reset() noexcept { warm_ = false; }
  /// Set the budget [s] (0: none); for the engine, derived from its period.
  void setBudget(double seconds) noexcept { opt_.budget = seconds; }
  /// The decision for reference time t from the measured state. No allocation.
  const NmpcStep& solve(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& p) noexcept;
  const NmpcStep& last() const { return last_; }

 private:
  std::shared_ptr<const model::RobotModel> m_;
  std::shared_ptr<const trajectory::JointTrajectory> ref_;
  NmpcOptions opt_;
  NmpcCost cost_;
  Powell powell_;
  LevenbergMarquardt lm_;
  NmpcStep last_;
  bool warm_ = false;
  Eigen::VectorXd previous_;
  std::chrono::steady_clock::time_point deadline_;
  std::function<bool()> expired_;
};

}  // namespace wb::nmpc
