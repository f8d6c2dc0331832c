// SPDX-License-Identifier: Apache-2.0
#include "SplineErrorPanel.hpp"

#include <QComboBox>
#include <QFile>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QTableWidget>
#include <QTextStream>
#include <QVBoxLayout>
#include <cmath>
#include <qwt_legend.h>
#include <qwt_legend_label.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_renderer.h>

#include "MethodStyle.hpp"

#include "FileDialogs.hpp"
#include "Units.hpp"

namespace wb::widgets {

SplineErrorPanel::SplineErrorPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  quantity_ = new QComboBox(this);
  quantity_->addItems({tr("tool position error [mm]"), tr("q"), tr("q'"), tr("q''")});
  joint_ = new QComboBox(this);
  joint_->setToolTip(tr("Joint shown for q, q', q''"));
  auto* png = new QPushButton(tr("Export plot..."), this);
  auto* csv = new QPushButton(tr("Export CSV..."), this);
  bar->addWidget(quantity_);
  bar->addWidget(joint_);
  bar->addStretch(1);
  bar->addWidget(png);
  bar->addWidget(csv);
  layout->addLayout(bar);
  plot_ = new QwtPlot(this);
  plot_->setCanvasBackground(Qt::white);
  plot_->setMinimumSize(240, 160);  // below Qwt's size hint, so the dock can be made short
  plot_->setAxisTitle(QwtPlot::xBottom, tr("time [s]"));
  auto* grid = new QwtPlotGrid;
  grid->setPen(QColor(220, 220, 220), 0.0, Qt::DotLine);
  grid->attach(plot_);
  auto* legend = new QwtLegend;
  legend->setDefaultItemMode(QwtLegendData::Checkable);
  plot_->insertLegend(legend, QwtPlot::RightLegend);
  connect(legend, &QwtLegend::checked, this, [this](const QVariant& info, bool on, int) {
    if (QwtPlotItem* item = plot_->infoToItem(info)) {
      item->setVisible(!on);  // checked = hidden, as the legend toggles
      plot_->replot();
    }
  });
  layout->addWidget(plot_, 1);
  table_ = new QTableWidget(0, 5, this);
  table_->setHorizontalHeaderLabels(
      {tr("method"), tr("max error [mm]"), tr("RMS [mm]"), tr("t of max [s]"), tr("limit violations")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->hide();
  table_->setMaximumHeight(125);
  table_->setMinimumHeight(60);
  layout->addWidget(table_);
  connect(quantity_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { rebuild(); });
  connect(joint_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { rebuild(); });
  connect(png, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export plot"), QStringLiteral("spline-errors.png"),
                                   tr("PNG (*.png);;SVG (*.svg);;PDF (*.pdf)"));
    if (!f.isEmpty()) exportPlot(f);
  });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export data"), QStringLiteral("spline-errors.csv"),
                                   tr("CSV (*.csv)"));
    if (!f.isEmpty()) exportCsv(f);
  });
}

void SplineErrorPanel::setStudy(std::shared_ptr<const trajectory::StudyResult> study) {
  study_ = std::move(study);
  const int n = study_ && !study_->knots.q.empty() ? static_cast<int>(study_->knots.q.front().size()) : 0;
  if (joint_->count() != n) {
    const QSignalBlocker b(joint_);
    joint_->clear();
    for (int j = 0; j < n; ++j) joint_->addItem(tr("J%1").arg(j + 1));
  }
  rebuild();
}

void SplineErrorPanel::rebuild() {
  for (auto& [m, c] : curves_) {
    c->detach();
    delete c;
  }
  curves_.clear();
  table_->setRowCount(0);
  if (!study_) {
    plot_->replot();
    return;
  }
  const int quantity = quantity_->currentIndex(), j = std::max(0, joint_->currentIndex());
  static const char* axis[] = {"|x - x_ref| [mm]", "q [rad | m]", "q' [rad/s | m/s]", "q'' [rad/s^2 | m/s^2]"};
  plot_->setAxisTitle(QwtPlot::yLeft, QString::fromLatin1(axis[quantity]));
  for (const auto& e : study_->entries) {
    QVector<QPointF> pts;
    const auto& s = e.sampled;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      double y = 0;
      switch (quantity) {
        case 0: y = 1e3 * s.error[i]; break;
        case 1: y = s.q[i][j]; break;
        case 2: y = s.qd[i][j]; break;
        default: y = s.qdd[i][j]; break;
      }
      pts.push_back({s.t[i], y});
    }
    auto* c = new QwtPlotCurve(QString::fromLatin1(trajectory::methodName(e.method)));
    c->setPen(methodColor(e.method), 1.6);
    c->setRenderHint(QwtPlotItem::RenderAntialiased);
    c->setSamples(pts);
    c->attach(plot_);
    curves_[e.method] = c;
    const int row = table_->rowCount();
    table_->insertRow(row);
    QString viol;
    for (const auto& v : s.violations)
      viol += QStringLiteral("%1 %2; ").arg(QString::fromStdString(v.jointName), QString::fromStdString(v.kind));
    const QStringList cells{QString::fromLatin1(trajectory::methodName(e.method)), fixed(1e3 * s.maxError, 3),
                            fixed(1e3 * s.rmsError, 3), fixed(s.timeOfMax, 3), viol.isEmpty() ? tr("none") : viol};
    for (int col = 0; col < cells.size(); ++col) {
      auto* item = new QTableWidgetItem(cells[col]);
      if (col == 0) item->setForeground(methodColor(e.method));
      table_->setItem(row, col, item);
    }
  }
  plot_->replot();
}

double SplineErrorPanel::curveMax(trajectory::Method m) const {
  const auto it = curves_.find(m);
  if (it == curves_.end()) return std::nan("");
  return it->second->maxYValue();
}

bool SplineErrorPanel::exportPlot(const QString& file) {
  const QString fmt = QFileInfo(file).suffix().toLower();
  if (fmt != QLatin1String("png") && fmt != QLatin1String("svg") && fmt != QLatin1String("pdf")) return false;
  QwtPlotRenderer r;
  r.renderDocument(plot_, file, fmt, QSizeF(240, 140), 110);
  return QFile::exists(file);
}

bool SplineErrorPanel::exportCsv(const QString& file) const {
  if (!study_) return false;
  QFile f(file);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  QTextStream out(&f);
  out << "t [s]";
  for (const auto& e : study_->entries) out << "," << trajectory::methodName(e.method) << " error [m]";
  out << "\n";
  const std::size_t n = study_->entries.empty() ? 0 : study_->entries.front().sampled.t.size();
  for (std::size_t i = 0; i < n; ++i) {
    out << QString::number(study_->entries.front().sampled.t[i], 'g', 10);
    for (const auto& e : study_->entries) out << "," << QString::number(e.sampled.error[i], 'g', 12);
    out << "\n";
  }
  return true;
}

}  // namespace wb::widgets
