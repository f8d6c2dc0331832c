// SPDX-License-Identifier: Apache-2.0
#pragma once
// One NMPC step: measure -> predict over the horizon -> optimise -> the decision p to apply;
// the next step warm-starts from it (the horizon's decision is held, so shifting it is p
// itself). Two solvers on the same cost: Powell as the thesis runs it (from the measured
// joints, appendix D's settings) and Levenberg-Marquardt. A third, DDP, solves the
// full-horizon MPC instead (ArmMpc: N decisions, the arm's dynamics as the model); its p is
// the first decision, a servo target (Servo plant) or joint torques (PdPlus plant: the
// torque-driven arm, without the PD+ loop). Anytime under a time budget.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nmpc/ArmMpc.hpp"
#include "nmpc/LevenbergMarquardt.hpp"
#include "nmpc/NmpcCost.hpp"
#include "nmpc/Powell.hpp"

namespace wb::nmpc {

enum class Solver { Powell, LevenbergMarquardt, Ddp };
const char* solverName(Solver s);  ///< "powell", "lm", "ddp"
[[nodiscard]] bool parseSolver(const std::string& name, Solver& out);
/// The controller's name in the comparison and on the engine: "nmpc-powell", "nmpc-lm", "nmpc-ddp".
const char* controllerName(Solver s);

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
  /// DDP: its horizon when `horizon` has no steps (none), its weights and iterations; the
  /// obstacle terms are `weights`' (box and sphere).
  int mpcSteps = 20;
  double mpcStep = 0.005;  ///< s
  ArmMpcWeights mpcWeights;
  dynamics::DynamicsOptions mpcDynamics;  ///< the torque model's (rotors, friction)
  DdpSettings ddp = mpcDdpSettings();
};

/// The full-horizon MPC's options from the NMPC's (plant, horizon, obstacle weights).
ArmMpcOptions armMpcOptions(const NmpcOptions& o);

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
  /// The full-horizon MPC (DDP), or null for the other solvers.
  ArmMpc* mpc() { return mpc_.get(); }
  const ArmMpc* mpc() const { return mpc_.get(); }
  /// Replace the spheres on line (the cameras'), in every cost in use. No allocation.
  int setSpheres(const Sphere* spheres, int count) noexcept;
  /// Forget the warm start (a new run).
  void reset() noexcept {
    warm_ = false;
    if (mpc_) mpc_->reset();
  }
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
  std::unique_ptr<ArmMpc> mpc_;
  NmpcStep last_;
  bool warm_ = false;
  Eigen::VectorXd previous_;
  std::chrono::steady_clock::time_point deadline_;
  std::function<bool()> expired_;
};

}  // namespace wb::nmpc
