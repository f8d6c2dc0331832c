// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QObject>
#include <QTimer>
#include <QVector>

#include "engine/ArmState.hpp"
#include "concurrency/LatestValue.hpp"

namespace wb::coreqt {

/// Drains an arm-state latest-value buffer on a GUI-thread timer and emits the freshest joint
/// values at most once per tick, so the GUI redraws at most at `hz` whatever the writer's
/// rate, and only when they changed: an arm at rest (the engine still publishes every cycle)
/// costs no redraw at all.
class ArmStateSource : public QObject {
  Q_OBJECT
 public:
  explicit ArmStateSource(concurrency::LatestValue<engine::ArmState>& buffer, double hz = 60.0, QObject* parent = nullptr);
  /// Read now; emits when the values moved by more than `kUnchanged` since the last emission.
  void poll();
  /// Emit the next fresh values even if they did not change (after a robot change, a connect).
  void refresh();
  /// rad or m: a change this small is not drawn (far below what any display shows).
  static constexpr double kUnchanged = 1e-7;
  const engine::ArmState& last() const { return last_; }
  /// At most `hz` emissions per second from now on (the 3D view's frame rate, say).
  void setRate(double hz);

 signals:
  void armStateChanged(const QVector<double>& q);

 private:
  concurrency::LatestValue<engine::ArmState>& buffer_;
  engine::ArmState last_;
  QVector<double> emitted_;
  bool force_ = true;
  QTimer timer_;
};

}  // namespace wb::coreqt
