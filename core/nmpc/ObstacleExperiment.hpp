// SPDX-License-Identifier: Apache-2.0
#pragma once
// The thesis's NMPC experiment on the RV-2F (ch. 7): joint 1 from 0 to pi/2 rad in 1500 ms
// and joint 2 from 0 to pi/15, with two obstacles on the path; the engine in virtual time on
// the simulated arm, the NMPC (any solver: Powell, LM, or the full-horizon MPC) as its controller.
#include <string>
#include <vector>

#include "engine/Sample.hpp"
#include "util/Statistics.hpp"
#include "nmpc/NmpcMotion.hpp"

namespace wb::nmpc {

enum class ObstacleKind { JointBoxes, Spheres };

struct ObstacleExperimentOptions {
  Solver solver = Solver::Powell;
  Horizon horizon = Horizon::none();  ///< appendix D's form: the penalty on the target alone
  ObstacleKind obstacles = ObstacleKind::JointBoxes;
  BoxTerm boxTerm = BoxTerm::Compact;  ///< Thesis: appendix D's atan product, for comparison
  double period = 3.5e-3;  ///< s, the engine cycle
  int mpcSteps = 20;       ///< DDP without a horizon preset: N steps of mpcStep
  double mpcStep = 0.005;  ///< s
};

struct ObstacleExperimentResult {
  ObstacleExperimentOptions options;
  std::vector<JointBox> boxes;
  std::vector<Sphere> spheres;
  std::vector<engine::CycleSample> samples;
  std::vector<double> stepSeconds;  ///< per cycle, the NMPC's solve time
  std::vector<double> cost;         ///< per cycle, the cost of the applied decision
  /// Per obstacle, the smallest distance over the run: rad outside a box (largest joint
  /// excess), m between the arm's links and a sphere; > 0: never entered.
  std::vector<double> minDistance;
  std::vector<double> minDistanceAt;  ///< s into the run where each minimum occurred
  double maxTrackingError = 0;        ///< max |q_ref - q| [rad]
  double rmsTrackingError = 0;        ///< RMS over cycles and joints [rad]
  double finalError = 0;              ///< when the motion ended (arrived, or at most 2 s after the reference), to the goal [rad]
  double arrivalTime = 0;             ///< s from the start to the end of the motion
  double maxDeviation = 0;            ///< largest |q2 - q2_ref| (how far it went round) [rad]
  int evaluationsMax = 0;             ///< cost evaluations in the worst step
  int deadlineStops = 0;              ///< steps the budget cut short
  bool stopped = false;               ///< the engine stopped (it should not)
  util::Percentiles stepTimes;        ///< s, wall time: informative, never asserted
};

/// The boxes the workbench places (stated in the README): half-size 0.12 rad in joints 1 and
/// 2, centred on the reference path at joint 1 = 0.5 and 1.1 rad; the other joints' half-sizes
/// are large (the boxes span them), as appendix D's 6-D boxes need.
std::vector<JointBox> thesisObstacles(const Eigen::VectorXd& start);
/// The same two places as spheres of radius 0.05 m around the tool point on the reference.
std::vector<Sphere> thesisSpheres(const model::RobotModel& m, const Eigen::VectorXd& start);

ObstacleExperimentResult runObstacleExperiment(const ObstacleExperimentOptions& opt = {});

}  // namespace wb::nmpc
