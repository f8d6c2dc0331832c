// SPDX-License-Identifier: Apache-2.0
#pragma once
// Replay of a recording (the recorder's CSV and its sidecar, or any CSV of numbers with a
// t_s column): a scrubber, play / pause at ×0.1–×10, a step by one cycle; linked Qwt plots of
// the chosen joint (measured and reference), the tracking error, the tool position and the
// cycle timing, the stops drawn as markers and one time cursor on all of them; dragging a
// span on any plot zooms all of them to it in time, and they are drawn at two points per
// pixel column. A second recording can be laid over it, aligned at the start or at its first
// stop (and shifted by hand), with a table of max and RMS tracking error per joint for both.
// The visible span exports as a recording of its own (CSV + sidecar) and the plots as
// PNG/SVG/PDF. The recorded pose at the cursor is offered to the 3D view (replayPose).
#include <QElapsedTimer>
#include <QTimer>
#include <QVector>
#include <QWidget>
#include <memory>
#include <vector>

#include "record/Recording.hpp"
#include "record/RecordingSummary.hpp"
#include "record/ReplayIndex.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;
class QwtPlot;
class QwtPlotMarker;

namespace wb::widgets {

class RedrawThrottle;
class WorkerTask;

class ReplayPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayPanel(QWidget* parent = nullptr);
  ~ReplayPanel() override;

  /// Read a recording on a worker thread (an hour's file takes a few seconds); `opened` says
  /// how it went. `compare`: as the second recording, laid over the first. False when a read
  /// is already running or there is no first recording to compare with.
  bool openFile(const QString& path, bool compare = false);
  bool busy() const;
  /// Close the second recording.
  void closeComparison();

  const record::Recording* recording() const { return a_.get(); }
  const record::Recording* comparison() const { return b_.get(); }
  double time() const { return time_; }
  void setTime(double t);
  double startTime() const;
  double endTime() const;
  /// Move by whole cycles (rows) from the cursor.
  void stepCycles(int n);
  void setPlaying(bool on);
  bool playing() const { return timer_.isActive(); }
  void setSpeed(double factor);  ///< 0.1 ... 10
  /// The span all plots show (s, the recording's time); the whole recording by default.
  void setSpan(double t0, double t1);
  double spanStart() const { return span0_; }
  double spanEnd() const { return span1_; }
  /// How the second recording is aligned: at the start or at each one's first stop, plus a shift [s].
  void setAlignment(bool atFirstStop, double shift);
  double comparisonShift() const;

  /// The visible span as a recording of its own (CSV and sidecar). False and `error` when not.
  bool exportSpan(const QString& file, QString& error);
  /// The shown plots stacked, PNG/SVG/PDF.
  bool exportPlots(const QString& file);

  QList<QwtPlot*> plots() const;
  /// Where the cursor is drawn on plot i (s), after pending redraws.
  double cursorOn(int plot);
  /// Points drawn now on plot i (after the per-pixel reduction), all its curves together.
  int pointsDrawn(int plot) const;
  QTableWidget* comparisonTable() const { return table_; }
  QString summaryText() const;
  QString message() const;
  /// The joint the plots show (from 1), 0: all.
  void setJoint(int joint);

 signals:
  void opened(bool ok, const QString& error);
  /// The recorded pose at the cursor (measured, commanded; rad) and a line saying what it is.
  void replayPose(const QVector<double>& measured, const QVector<double>& commanded, const QString& banner);
  /// The operator went back to the live arm (Live view), or the recording was closed.
  void replayEnded();

 protected:
  bool eventFilter(QObject* watched, QEvent* e) override;

 private:
  struct Columns {
    const std::vector<double>* t = nullptr;
    std::vector<const std::vector<double>*> q, qRef, qCmd;
    const std::vector<double>*x = nullptr, *y = nullptr, *z = nullptr, *wake = nullptr, *compute = nullptr;
  };
  static Columns columnsOf(const record::Recording& r);
  void finishOpen(const QString& error);
  void redraw();
  void moveCursor();
  void showSummary();
  void showTable();
  void emitPose();

  std::shared_ptr<const record::Recording> a_, b_, loading_;
  bool loadingCompare_ = false;
  QString loadingPath_;
  Columns ca_, cb_;
  record::RecordingSummary sa_, sb_;
  std::vector<record::StopEvent> stopsA_, stopsB_;
  double time_ = 0, span0_ = 0, span1_ = 0, speed_ = 1, manualShift_ = 0;
  bool alignAtStop_ = false;
  QTimer timer_;
  QElapsedTimer clock_;
  WorkerTask* task_ = nullptr;
  RedrawThrottle* redrawLater_ = nullptr;
  RedrawThrottle* cursorLater_ = nullptr;

  QPushButton *open_, *compare_, *closeCompare_, *play_, *back_, *forward_, *live_, *whole_, *exportCsv_, *exportPlots_;
  QComboBox *speedBox_, *jointBox_, *alignBox_;
  QDoubleSpinBox* shiftBox_;
  QSlider* scrub_;
  QLabel *timeLabel_, *summary_, *message_;
  QCheckBox* show_[4];
  QwtPlot* plots_[4];
  QwtPlotMarker* cursor_[4];
  std::vector<QwtPlotMarker*> stopMarkers_;
  QTableWidget* table_;
  QWidget* alignRow_;
};

}  // namespace wb::widgets
