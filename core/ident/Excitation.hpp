// SPDX-License-Identifier: Apache-2.0
#pragma once
// Excitation of one axis of the simulated robot, as the thesis identifies the RV-2F: the
// maker's controller closes each axis's loop, so the input is the joint target and the
// output the joint. Signals: step, square wave, PRBS (a maximum-length shift register held
// for a bit time) and a linear chirp, all about the axis's start position, kept inside its
// range and within the controller's per-cycle step (the accepted target is the input).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "ident/Estimation.hpp"
#include "model/RobotModel.hpp"

namespace wb::ident {

enum class Signal { Step, Square, Prbs, Chirp };
[[nodiscard]] bool parseSignal(const std::string& name, Signal& out);
const char* signalName(Signal s);

struct ExcitationOptions {
  Signal signal = Signal::Square;
  double amplitude = 0.2;   ///< rad (or m)
  double period = 2.0;      ///< s, square wave
  double bitTime = 0.1;     ///< s, PRBS
  double f0 = 0.2, f1 = 5;  ///< Hz, chirp from f0 to f1 over the duration
  double duration = 10;     ///< s
  double stepAt = 0.5;      ///< s, the step's time
  unsigned seed = 1;        ///< PRBS register's start state
};

/// The signal (deviation from the start, rad) at n samples of dt.
Eigen::VectorXd excitationSignal(const ExcitationOptions& o, double dt, Eigen::Index n);

struct ExcitationRun {
  std::vector<double> t;
  Eigen::VectorXd target, q, qd;  ///< the accepted target of the axis, its position and velocity
  IdData data() const;
  double dt = 0;
  std::vector<std::string> warnings;  ///< e.g. the amplitude clipped to the range
};

/// Run on the simulated controller at `period` from the robot's ready pose (or `start`);
/// the other axes hold. Throws std::invalid_argument for a bad axis or options.
ExcitationRun runExcitation(const model::RobotModel& m, int axis, const ExcitationOptions& o, double period,
                            const Eigen::VectorXd& start = {});

/// CSV with the recorder's column names: t_s, q_cmd<N>_rad, q<N>_rad, qd<N>_rad_per_s.
void writeExcitationCsv(const ExcitationRun& r, int axis, const std::string& path);

}  // namespace wb::ident
