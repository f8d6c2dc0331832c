// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "RedrawThrottle.hpp"
// Jitter panel: the engine's wake latency and compute time per cycle against time (a
// scrolling window, min/max-decimated to the plot's width), a histogram of the wake latency,
// and a percentile table for the session; export to PNG/SVG/PDF and CSV. Fed batches of
// samples by the window (30-60 Hz); it redraws once per batch.
#include <QWidget>
#include <deque>
#include <vector>

#include "engine/Sample.hpp"
#include "engine/TimingStats.hpp"

class QLabel;
class QTableWidget;
class QDoubleSpinBox;
class QwtPlot;
class QwtPlotCurve;
class QwtPlotHistogram;

namespace wb::widgets {

class JitterPanel : public QWidget {
  Q_OBJECT
 public:
  explicit JitterPanel(QWidget* parent = nullptr);

  QwtPlot* timePlot() const { return plot_; }
  QwtPlot* histogramPlot() const { return hist_; }
  QTableWidget* table() const {
    throttle_->flush();
    return table_;
  }
  std::size_t pointCount() const { return points_.size(); }
  const engine::TimingStats& wakeStats() const { return wake_; }
  const engine::TimingStats& computeStats() const { return compute_; }
  std::uint64_t overruns() const { return overruns_; }
  /// Points the time plot currently draws (after decimation).
  int plottedPoints() const;

  bool exportPlot(const QString& file);  ///< png, svg or pdf (time plot and histogram)
  bool exportCsv(const QString& file) const;

  static constexpr std::size_t kMaxPoints = 20000;  ///< ~70 s at 286 Hz; older points fall off

 public slots:
  void addSamples(const std::vector<wb::engine::CycleSample>& batch);
  void clear();

 private:
  RedrawThrottle* throttle_;
  struct Point {
    double t, wakeUs, computeUs, periodUs;
  };
  void redraw();
  void fillTable();

  std::deque<Point> points_;
  engine::TimingStats wake_, compute_, period_;
  std::uint64_t overruns_ = 0;
  QwtPlot *plot_ = nullptr, *hist_ = nullptr;
  QwtPlotCurve *wakeCurve_ = nullptr, *computeCurve_ = nullptr;
  QwtPlotHistogram* histogram_ = nullptr;
  QTableWidget* table_ = nullptr;
  QDoubleSpinBox* window_ = nullptr;
  QLabel* overrunLabel_ = nullptr;
};

}  // namespace wb::widgets
