#pragma once
// The thesis's NMPC experiment on the RV-2F (ch. 7): joint 1 from 0 to pi/2 rad in 1500 ms
// and joint 2 from 0 to pi/15, with two joint-space boxes on the path; the engine in virtual
// time on the simulated arm, the thesis-mode NMPC as its controller.
#include <string>
#include <vector>

#include "engine/Sample.hpp"
#include "nmpc/Penalty.hpp"
#include "nmpc/ThesisNmpc.hpp"

namespace wb::nmpc {

struct ObstacleExperimentResult {
  std::vector<JointBox> obstacles;
  std::vector<engine::CycleSample> samples;
  std::vector<double> minDistance;   ///< per obstacle, over the measured joints [rad] (> 0: never entered)
  double maxTrackingError = 0;       ///< max |q_ref - q| [rad]
  double finalError = 0;             ///< at the end [rad]
  double maxDeviation = 0;           ///< largest |q2 - q2_ref| while passing (how far it went round) [rad]
  int evaluationsMax = 0;            ///< Powell's penalty evaluations in the worst step
  bool stopped = false;              ///< the engine stopped (it should not)
};

/// The two obstacles the workbench places (stated in the README): boxes of half-size 0.12 rad
/// in joints 1 and 2 centred on the reference path at joint 1 = 0.5 and 1.1 rad; the other
/// joints' half-sizes are large (the boxes span them), as appendix D's 6-D boxes need.
std::vector<JointBox> thesisObstacles(const Eigen::VectorXd& start);

ObstacleExperimentResult runObstacleExperiment(const ThesisNmpcOptions& opt = {}, double period = 3.5e-3);

}  // namespace wb::nmpc
