// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "RedrawThrottle.hpp"
// Servo monitor: an oscilloscope over the MELFA link's three monitor slots (motor currents,
// encoder pulses, filtered command... per axis, every cycle). Choose each slot's data type
// (sent to the link), which slot/axis pairs to draw, a window, a trigger (channel, level,
// edge, pre-trigger; roll, auto, normal or single), freeze, two cursors (left and right
// click on the plot) with their readout, and export the frame as PNG/SVG/PDF or CSV.
#include <QWidget>
#include <array>
#include <vector>

#include "ScopeCapture.hpp"
#include "engine/Sample.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QwtPlot;
class QwtPlotCurve;
class QwtPlotMarker;

namespace wb::widgets {

class ServoMonitorPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ServoMonitorPanel(QWidget* parent = nullptr);

  /// The arm's axes (the channels offered).
  void setAxisCount(int n);
  /// The slot types asked for (does not emit monitorTypesChanged).
  void setMonitorTypes(const link::MonitorTypes& t);
  link::MonitorTypes monitorTypes() const;
  void setSettings(const ScopeSettings& s);
  ScopeSettings settings() const;
  /// Draw slot `slot`, axis `axis` (from 0).
  void setChannelShown(int slot, int axis, bool on);
  void setFrozen(bool on);
  /// Cursor 0 or 1 at time t in the frame's time base.
  void setCursor(int which, double t);
  QString cursorText() const;

  const ScopeCapture& capture() const { return scope_; }
  QwtPlot* plot() const { return plot_; }
  int curveCount() const;
  bool exportPlot(const QString& file);  ///< png, svg or pdf
  bool exportCsv(const QString& file) const;

 public slots:
  void addSamples(const std::vector<wb::engine::CycleSample>& batch);
  void clear();

 signals:
  void monitorTypesChanged(const wb::link::MonitorTypes& types);

 protected:
  bool eventFilter(QObject* o, QEvent* e) override;

 private:
  RedrawThrottle* throttle_;
  void applySettings();
  void redraw();
  void updateCursorText();
  QString channelName(int slot, int axis) const;

  ScopeCapture scope_;
  int axes_ = 6;
  std::array<QComboBox*, link::kMonitorSlots> typeBox_{};
  std::array<std::array<QCheckBox*, 8>, link::kMonitorSlots> show_{};
  QComboBox *mode_ = nullptr, *trigChannel_ = nullptr, *edge_ = nullptr;
  QDoubleSpinBox *level_ = nullptr, *window_ = nullptr, *pre_ = nullptr;
  QPushButton *freeze_ = nullptr, *arm_ = nullptr;
  QLabel *state_ = nullptr, *cursorLabel_ = nullptr;
  QwtPlot* plot_ = nullptr;
  std::vector<QwtPlotCurve*> curves_;
  std::array<QwtPlotMarker*, 2> cursor_{};
  std::array<bool, 2> cursorSet_{};
  QwtPlotMarker* triggerMarker_ = nullptr;
  std::uint64_t drawnSerial_ = ~0ull;
};

}  // namespace wb::widgets
