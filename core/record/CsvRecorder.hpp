// SPDX-License-Identifier: Apache-2.0
#pragma once
// Writes engine samples as CSV (one header line with units in the column names, numbers
// only, so pandas and PlotJuggler read it without options) plus a JSON sidecar
// (<file>.json) describing the run. Whole lines are buffered and written at flush(), so a
// killed process leaves a readable file that ends on a complete line. t_s starts at 0 with
// the recording (the engine's own clock is engine_t_s); the tool pose, commanded and
// measured, comes from forward kinematics on the drain's thread. The sidecar is written at
// open() ("finished": false) and again at close() with the end time, the cycles, the
// samples dropped and why it ended.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "engine/Sample.hpp"

namespace wb::model {
struct RobotModel;
}
namespace wb::kinematics {
struct KinematicsWorkspace;
}

namespace wb::record {

struct RunInfo {
  std::string robot, link, controller;
  double period = 0;  ///< s
  int dof = 0;
  /// The arm, for the tool pose columns. Null: loaded by `robot` name; when that fails too
  /// (a robot file no longer there), the recording has no pose columns and the sidecar says so.
  std::shared_ptr<const model::RobotModel> model = nullptr;
};

class CsvRecorder {
 public:
  CsvRecorder();
  ~CsvRecorder();
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  /// Create the CSV and its sidecar. False with `error` naming the file and the reason.
  [[nodiscard]] bool open(const std::string& path, const RunInfo& info, std::string& error);
  /// No allocation once the line buffer has grown to a flush interval's worth.
  void write(const engine::CycleSample& s);
  /// Hand the buffered lines to the operating system.
  void flush();
  /// Write what is left and finalise the sidecar; `reason` says why the recording ended.
  void close(const std::string& reason = "stopped");
  bool isOpen() const { return f_ != nullptr; }
  std::uint64_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

  /// The CSV's header; `pose` adds the tool pose columns (commanded, then measured).
  static std::string header(int dof, bool pose = true);

 private:
  bool writeSidecar(const std::string* endReason) const;

  std::FILE* f_ = nullptr;
  std::string path_, buffer_, startStamp_;
  RunInfo info_;
  int dof_ = 0;
  std::uint64_t rows_ = 0;
  // The pose: the model, its workspace and the joints, allocated at open().
  std::shared_ptr<const model::RobotModel> model_;
  std::unique_ptr<kinematics::KinematicsWorkspace> ws_;
  Eigen::VectorXd joints_;
  std::string poseNote_;
  // What the final sidecar reports.
  double t0_ = 0, tLast_ = 0;
  std::uint64_t firstCycle_ = 0, lastCycle_ = 0;
  engine::StopReason lastStop_ = engine::StopReason::None;
};

}  // namespace wb::record
