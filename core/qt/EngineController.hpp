// SPDX-License-Identifier: Apache-2.0
#pragma once
// The GUI's handle on the engine: connects a link, starts the engine thread and the sample
// drain, and on a GUI-thread timer (50 Hz) hands the new samples over as one batch and the
// engine status when it changed. The engine thread never touches a QObject.
#include <QObject>
#include <QString>
#include <QTimer>
#include <functional>
#include <memory>
#include <vector>

#include "link/AxisResponse.hpp"

#include "engine/Engine.hpp"
#include "model/RobotModel.hpp"
#include "record/SampleDrain.hpp"

namespace wb::coreqt {

class EngineController : public QObject {
  Q_OBJECT
 public:
  explicit EngineController(QObject* parent = nullptr);
  ~EngineController() override;

  /// Connect to "sim" or "melfa://HOST[:PORT]" with `model` (kept alive while connected).
  /// False with `error` set; the previous connection is closed either way.
  /// simStart: the simulated arm's start pose (empty: the robot's ready pose).
  bool connectLink(const QString& spec, std::shared_ptr<const model::RobotModel> model, double period, QString& error,
                   const Eigen::VectorXd& simStart = {});
  void disconnectLink();
  /// Simulated axes that answer as identified models, from the next "sim" connection on
  /// (empty: every axis is its servo and the rigid body).
  void setSimAxes(std::vector<link::AxisResponse> axes) { simAxes_ = std::move(axes); }
  const std::vector<link::AxisResponse>& simAxes() const { return simAxes_; }
  enum class AxisApplied { FromNextConnection, Reconnected, Refused };
  /// Make simulated axis r.axis answer as `r` (replacing any model it had). While a
  /// simulated link runs, `reconnect` (which connects "sim" again the way the caller does)
  /// brings it in now; when that fails the previous axes are restored and reconnected, and
  /// the result is Refused with `error` from the failed connection.
  AxisApplied applySimAxis(const link::AxisResponse& r, const std::function<bool(QString& error)>& reconnect, QString& error);
  bool connected() const { return engine_ != nullptr; }
  QString linkName() const { return linkName_; }
  const model::RobotModel* model() const { return model_.get(); }

  /// Queue a command; false (and a status message) when not connected or the queue is full.
  bool post(engine::EngineCommand c);
  /// E-stop now, past the queue (the engine takes it at its next cycle). No-op when not connected.
  void eStop();
  /// Liveness: motion stops when this (GUI) thread does not answer for `seconds` (0: off).
  /// Applies now and to the next connections. Default 0.5 s, like the jog dead-man.
  void setLivenessTimeout(double seconds);
  double livenessTimeout() const { return liveness_; }
  /// True while the engine's last status says it commands motion.
  bool moving() const { return engine_ && status_.moving && status_.stop == engine::StopReason::None; }
  bool stopped() const { return engine_ && status_.stop != engine::StopReason::None; }
  concurrency::LatestValue<engine::ArmState>* armState() { return engine_ ? &engine_->armState() : nullptr; }
  const engine::EngineStatus& lastStatus() const { return status_; }

  bool startRecording(const QString& path, QString& error);
  void stopRecording();
  bool recording() const { return drain_ && drain_->recording(); }
  /// CPU time of the engine's thread (s); 0 when not connected.
  double engineThreadCpuSeconds() const { return engine_ ? engine_->threadCpuSeconds() : 0; }
  /// Samples the GUI's copy of the stream could not take (the engine's own ring: lastStatus()).
  std::uint64_t guiSamplesDropped() const { return drain_ ? drain_->forwardDropped() : 0; }
  double period() const { return engine_ ? engine_->period() : 0; }
  /// Drain now (tests; the timer does this on its own).
  void poll();

 signals:
  void connectionChanged(bool connected);
  void samplesArrived(const std::vector<wb::engine::CycleSample>& batch);
  void statusChanged(const wb::engine::EngineStatus& status);

 private:
  std::shared_ptr<const model::RobotModel> model_;
  std::unique_ptr<engine::Engine> engine_;
  std::unique_ptr<concurrency::SpscRing<engine::CycleSample>> forward_;
  std::unique_ptr<record::SampleDrain> drain_;
  std::vector<engine::CycleSample> batch_;
  engine::EngineStatus status_;
  QString linkName_;
  std::vector<link::AxisResponse> simAxes_;
  QTimer timer_;
  QTimer heartbeat_;
  double liveness_ = 0.5;
};

}  // namespace wb::coreqt
