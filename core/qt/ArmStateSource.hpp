// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QObject>
#include <QTimer>
#include <QVector>

#include "engine/ArmState.hpp"
#include "concurrency/LatestValue.hpp"

namespace wb::coreqt {

/// Drains an arm-state latest-value buffer on a GUI-thread timer and emits the freshest joint
/// values once per tick, so the GUI redraws at most at `hz` whatever the writer's rate.
class ArmStateSource : public QObject {
  Q_OBJECT
 public:
  explicit ArmStateSource(concurrency::LatestValue<engine::ArmState>& buffer, double hz = 60.0, QObject* parent = nullptr);
  /// Read now (tests, and the first frame after a robot change).
  void poll();
  const engine::ArmState& last() const { return last_; }

 signals:
  void armStateChanged(const QVector<double>& q);

 private:
  concurrency::LatestValue<engine::ArmState>& buffer_;
  engine::ArmState last_;
  QTimer timer_;
};

}  // namespace wb::coreqt
