// SPDX-License-Identifier: Apache-2.0
#include "PlotExport.hpp"

#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QPainter>
#include <QPdfWriter>
#include <QSvgGenerator>
#include <numeric>
#include <qwt_plot.h>
#include <qwt_plot_renderer.h>

namespace wb::widgets {

bool exportPlots(const std::vector<QwtPlot*>& plots, const std::vector<double>& widths, const QString& file, bool rows) {
  const QString fmt = QFileInfo(file).suffix().toLower();
  if (fmt != QLatin1String("png") && fmt != QLatin1String("svg") && fmt != QLatin1String("pdf")) return false;
  if (plots.empty() || widths.size() != plots.size()) return false;
  const double total = std::accumulate(widths.begin(), widths.end(), 0.0);
  const int dpi = 110;
  const QSizeF mm = rows ? QSizeF(240, 70 * plots.size()) : QSizeF(320, 120);
  const QSizeF px(mm.width() / 25.4 * dpi, mm.height() / 25.4 * dpi);
  QwtPlotRenderer r;
  auto paint = [&](QPainter& p) {
    double at = 0;
    for (std::size_t i = 0; i < plots.size(); ++i) {
      const double share = widths[i] / total;
      const QRectF cell = rows ? QRectF(0, at * px.height(), px.width(), share * px.height())
                               : QRectF(at * px.width(), 0, share * px.width(), px.height());
      r.render(plots[i], &p, cell);
      at += share;
    }
  };
  const QSize size = px.toSize();
  if (fmt == QLatin1String("png")) {
    QImage img(size, QImage::Format_ARGB32);
    img.fill(Qt::white);
    QPainter p(&img);
    paint(p);
    p.end();
    return img.save(file);
  }
  if (fmt == QLatin1String("svg")) {
    QSvgGenerator g;
    g.setFileName(file);
    g.setSize(size);
    g.setViewBox(QRect(QPoint(0, 0), size));
    QPainter p(&g);
    paint(p);
    p.end();
    return QFile::exists(file);
  }
  QPdfWriter w(file);
  w.setResolution(dpi);
  w.setPageSize(QPageSize(mm, QPageSize::Millimeter));
  w.setPageMargins(QMarginsF(0, 0, 0, 0));
  QPainter p(&w);
  paint(p);
  p.end();
  return QFile::exists(file);
}

}  // namespace wb::widgets
