// SPDX-License-Identifier: Apache-2.0
#pragma once
// Encoder panel: the RV-2F's encoder buses read on their own thread (core EncoderMonitor),
// from serial ports or a replayed capture (a file, or a demo capture generated with noise,
// dropped bytes and corrupted frames). Per axis: ID, raw count, absolute count, joint angle
// and rate, the parser's error counters; a live plot of the angles; and, when the engine
// runs, the controller's joints beside them with the difference (after "Align").
#include <QWidget>
#include <memory>
#include <vector>

#include "encoder/EncoderMonitor.hpp"
#include "engine/Sample.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;
class QTimer;
class QwtPlot;

namespace wb::widgets {

class EncoderPanel : public QWidget {
  Q_OBJECT
 public:
  explicit EncoderPanel(QWidget* parent = nullptr);
  ~EncoderPanel() override;

  void setRobot(const model::RobotModel& m);
  /// Start reading: "replay" of `file`, "demo" (a generated capture) or "serial" on
  /// comma-separated devices. False with the reason shown (and in `error`).
  bool startSource(const QString& kind, const QString& what, QString& error);
  void stopSource();
  bool running() const;
  /// Encoder angle offsets so that each axis reads the controller's joint now.
  void alignToController();
  /// Take the newest snapshot now (tests; a 50 Hz timer does it otherwise).
  void poll();
  const encoder::Snapshot& snapshot() const { return snap_; }
  double difference(int axis) const;  ///< rad, encoder - controller (NaN without both)
  QTableWidget* table() const { return table_; }
  QwtPlot* plot() const { return plot_; }
  QString statusText() const;

 public slots:
  void addSamples(const std::vector<wb::engine::CycleSample>& batch);

 private:
  void refresh();

  std::unique_ptr<encoder::EncoderMonitor> monitor_;
  std::vector<encoder::AxisScale> scales_;
  std::vector<double> gear_;
  encoder::Snapshot snap_;
  engine::CycleSample lastSample_;
  bool haveSample_ = false;
  std::array<double, encoder::kMaxAxes> offset_{};
  std::vector<std::vector<double>> histT_, histA_;
  QComboBox* kind_ = nullptr;
  QLineEdit* what_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QCheckBox* loop_ = nullptr;
  QPushButton *start_ = nullptr, *align_ = nullptr;
  QTableWidget* table_ = nullptr;
  QwtPlot* plot_ = nullptr;
  QLabel *status_ = nullptr, *scaleNote_ = nullptr;
  QTimer* timer_ = nullptr;
  int dof_ = 6;
};

}  // namespace wb::widgets
