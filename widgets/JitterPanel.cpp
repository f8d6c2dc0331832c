// SPDX-License-Identifier: Apache-2.0
#include "JitterPanel.hpp"

#include "PlotExport.hpp"

#include <QDoubleSpinBox>
#include <QFile>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTextStream>
#include <QVBoxLayout>
#include <algorithm>
#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_histogram.h>
#include <qwt_scale_engine.h>

#include "FileDialogs.hpp"
#include "Units.hpp"

namespace wb::widgets {

JitterPanel::JitterPanel(QWidget* parent) : QWidget(parent), throttle_(new RedrawThrottle(this, [this] { redraw(); })) {
  auto* outer = new QVBoxLayout(this);
  auto* plots = new QHBoxLayout;
  plot_ = new QwtPlot(this);
  plot_->setObjectName(QStringLiteral("jitterTimePlot"));
  plot_->setAxisTitle(QwtPlot::xBottom, tr("time [s]"));
  plot_->setAxisTitle(QwtPlot::yLeft, tr("duration [µs]"));
  plot_->setCanvasBackground(Qt::white);
  plot_->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  auto* grid = new QwtPlotGrid;
  grid->setMajorPen(QColor(220, 220, 220), 0, Qt::DotLine);
  grid->attach(plot_);
  wakeCurve_ = new QwtPlotCurve(tr("wake latency"));
  wakeCurve_->setPen(QColor(21, 101, 192), 1.2);
  wakeCurve_->attach(plot_);
  computeCurve_ = new QwtPlotCurve(tr("compute time"));
  computeCurve_->setPen(QColor(239, 108, 0), 1.2);
  computeCurve_->attach(plot_);

  hist_ = new QwtPlot(this);
  hist_->setObjectName(QStringLiteral("jitterHistogram"));
  hist_->setAxisTitle(QwtPlot::xBottom, tr("wake latency [µs]"));
  hist_->setAxisTitle(QwtPlot::yLeft, tr("cycles"));
  hist_->setAxisScaleEngine(QwtPlot::yLeft, new QwtLogScaleEngine);
  hist_->setCanvasBackground(Qt::white);
  histogram_ = new QwtPlotHistogram(tr("wake latency"));
  histogram_->setBrush(QColor(21, 101, 192, 160));
  histogram_->setPen(QColor(13, 71, 161));
  histogram_->setBaseline(0.8);  // log axis: bars rise from just under one cycle
  histogram_->attach(hist_);
  plot_->setMinimumSize(300, 160);
  hist_->setMinimumSize(200, 160);
  plots->addWidget(plot_, 3);
  plots->addWidget(hist_, 2);
  outer->addLayout(plots, 1);

  // Statistics in rows, quantities in columns: narrow enough to sit beside the plots.
  table_ = new QTableWidget(7, 3, this);
  table_->setObjectName(QStringLiteral("jitterTable"));
  table_->setHorizontalHeaderLabels({tr("wake [µs]"), tr("compute [µs]"), tr("period [µs]")});
  table_->setVerticalHeaderLabels({tr("min"), tr("mean"), tr("p50"), tr("p99"), tr("p99.9"), tr("max"), tr("cycles")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->setDefaultSectionSize(22);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setFixedWidth(330);
  table_->setMinimumHeight(7 * 22 + 30);
  auto* side = new QVBoxLayout;
  side->addWidget(table_);
  window_ = new QDoubleSpinBox(this);
  window_->setRange(1, 60);
  window_->setValue(10);
  window_->setSuffix(tr(" s window"));
  window_->setToolTip(tr("Seconds of history in the time plot"));
  overrunLabel_ = new QLabel(tr("overruns: 0"), this);
  overrunLabel_->setObjectName(QStringLiteral("overruns"));
  auto* reset = new QPushButton(tr("Reset"), this);
  reset->setToolTip(tr("Clear the statistics and the plot"));
  auto* png = new QPushButton(tr("Export plot..."), this);
  auto* csv = new QPushButton(tr("Export CSV..."), this);
  auto* row1 = new QHBoxLayout;
  row1->addWidget(window_);
  row1->addWidget(overrunLabel_);
  auto* row2 = new QHBoxLayout;
  row2->addWidget(reset);
  row2->addWidget(png);
  row2->addWidget(csv);
  side->addLayout(row1);
  side->addLayout(row2);
  side->addStretch(1);
  plots->addLayout(side);
  connect(reset, &QPushButton::clicked, this, &JitterPanel::clear);
  connect(window_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double) { redraw(); });
  connect(png, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export plot"), QStringLiteral("jitter.png"),
                                   tr("Images (*.png *.svg *.pdf)"));
    if (!f.isEmpty()) exportPlot(f);
  });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export data"), QStringLiteral("jitter.csv"),
                                   tr("CSV (*.csv)"));
    if (!f.isEmpty()) exportCsv(f);
  });
  fillTable();
}

void JitterPanel::addSamples(const std::vector<wb::engine::CycleSample>& batch) {
  if (batch.empty()) return;
  for (const auto& s : batch) {
    points_.push_back({s.t, s.wakeLatencyNs * 1e-3, s.computeNs * 1e-3, s.periodNs * 1e-3});
    wake_.add(s.wakeLatencyNs);
    compute_.add(s.computeNs);
    if (s.cycle > 0) period_.add(s.periodNs);  // the first cycle has no previous wake
    if (s.flags & engine::kOverrun) ++overruns_;
  }
  while (points_.size() > kMaxPoints) points_.pop_front();
  throttle_->request();  // 50 batches a second arrive; drawn at most 10 times, and only when shown
}

void JitterPanel::clear() {
  points_.clear();
  wake_.reset();
  compute_.reset();
  period_.reset();
  overruns_ = 0;
  redraw();
}

void JitterPanel::redraw() {
  QVector<double> t, w, c;
  if (!points_.empty()) {
    const double t1 = points_.back().t, t0 = t1 - window_->value();
    auto first = std::lower_bound(points_.begin(), points_.end(), t0, [](const Point& p, double v) { return p.t < v; });
    const auto count = static_cast<int>(std::distance(first, points_.end()));
    const int columns = std::max(100, plot_->canvas()->width());
    if (count <= 2 * columns) {
      for (auto it = first; it != points_.end(); ++it) {
        t.push_back(it->t);
        w.push_back(it->wakeUs);
        c.push_back(it->computeUs);
      }
    } else {
      // Min and max per pixel column keep every spike visible at any zoom.
      const double span = std::max(1e-9, t1 - t0) / columns;
      auto it = first;
      for (int col = 0; col < columns && it != points_.end(); ++col) {
        const double end = t0 + (col + 1) * span;
        double wMin = 1e300, wMax = -1e300, cMin = 1e300, cMax = -1e300, tc = it->t;
        bool any = false;
        for (; it != points_.end() && (it->t < end || col == columns - 1); ++it) {
          wMin = std::min(wMin, it->wakeUs);
          wMax = std::max(wMax, it->wakeUs);
          cMin = std::min(cMin, it->computeUs);
          cMax = std::max(cMax, it->computeUs);
          any = true;
        }
        if (!any) continue;
        t << tc << tc;
        w << wMin << wMax;
        c << cMin << cMax;
      }
    }
    plot_->setAxisScale(QwtPlot::xBottom, std::max(0.0, t0), std::max(t1, window_->value()));
  }
  wakeCurve_->setSamples(t, w);
  computeCurve_->setSamples(t, c);
  plot_->replot();

  // Histogram: 60 bins up to the p99.9 (the rest in the last bin), from the 1 us bins.
  QVector<QwtIntervalSample> bars;
  if (wake_.count() > 0) {
    const auto s = wake_.summary();
    const double top = std::max(10.0, s.max * 1e6);
    const int nBars = 60;
    const double width = std::ceil(top / nBars);
    std::vector<double> counts(nBars, 0);
    const auto& bins = wake_.bins();
    for (std::size_t b = 0; b < bins.size(); ++b)
      if (bins[b]) counts[std::min<std::size_t>(nBars - 1, static_cast<std::size_t>(b / width))] += bins[b];
    for (int k = 0; k < nBars; ++k)
      if (counts[k] > 0) bars.push_back(QwtIntervalSample(counts[k], k * width, (k + 1) * width));
  }
  histogram_->setSamples(bars);
  hist_->replot();
  fillTable();
}

void JitterPanel::fillTable() {
  const engine::TimingStats* stats[3] = {&wake_, &compute_, &period_};
  for (int r = 0; r < 3; ++r) {
    const auto s = stats[r]->summary();
    const double v[6] = {s.min, s.mean, s.p50, s.p99, s.p999, s.max};
    for (int c = 0; c < 6; ++c) {
      auto* item = new QTableWidgetItem(s.count ? fixed(v[c] * 1e6, 0) : QStringLiteral("-"));
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(c, r, item);
    }
    auto* n = new QTableWidgetItem(QString::number(s.count));
    n->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(6, r, n);
  }
  overrunLabel_->setText(tr("overruns: %1").arg(overruns_));
}

int JitterPanel::plottedPoints() const {
  throttle_->flush();
  return static_cast<int>(wakeCurve_->dataSize());
}

bool JitterPanel::exportPlot(const QString& file) {
  throttle_->flush();
  return exportPlots({plot_, hist_}, {0.6, 0.4}, file);
}

bool JitterPanel::exportCsv(const QString& file) const {
  QFile f(file);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  QTextStream out(&f);
  out << "t_s,wake_latency_us,compute_us,period_us\n";
  for (const auto& p : points_) out << p.t << "," << p.wakeUs << "," << p.computeUs << "," << p.periodUs << "\n";
  return true;
}

}  // namespace wb::widgets
