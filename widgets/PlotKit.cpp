// SPDX-License-Identifier: Apache-2.0
#include "PlotKit.hpp"

#include <algorithm>
#include <qwt_legend.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>

namespace wb::widgets {

QwtPlot* makePlot(QWidget* parent, const QString& name, const QString& yTitle, const QString& xTitle) {
  auto* p = new QwtPlot(parent);
  p->setObjectName(name);
  p->setAxisTitle(QwtPlot::xBottom, xTitle.isEmpty() ? QObject::tr("time [s]") : xTitle);
  p->setAxisTitle(QwtPlot::yLeft, yTitle);
  p->setCanvasBackground(Qt::white);
  p->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  p->setMinimumSize(260, 150);
  auto* grid = new QwtPlotGrid;
  grid->setMajorPen(QColor(220, 220, 220), 0, Qt::DotLine);
  grid->attach(p);
  return p;
}

QwtPlotCurve* addCurve(QwtPlot* plot, const QString& title, const std::vector<double>& x, const std::vector<double>& y,
                       const QColor& colour, bool dashed, QwtPlot::Axis axis) {
  auto* c = new QwtPlotCurve(title);
  c->setPen(colour, dashed ? 1.0 : 1.4, dashed ? Qt::DashLine : Qt::SolidLine);
  c->setRenderHint(QwtPlotItem::RenderAntialiased);
  c->setSamples(x.data(), y.data(), static_cast<int>(std::min(x.size(), y.size())));
  c->setYAxis(axis);
  if (title.isEmpty()) c->setItemAttribute(QwtPlotItem::Legend, false);
  c->attach(plot);
  return c;
}

void clearCurves(QwtPlot* p) { p->detachItems(QwtPlotItem::Rtti_PlotCurve, true); }

}  // namespace wb::widgets
