// SPDX-License-Identifier: Apache-2.0
#pragma once
// The panels' plot habits: a white Qwt plot with a legend and a dotted grid, curves from
// plain vectors (solid or dashed), and clearing them.
#include <QColor>
#include <QString>
#include <qwt_plot.h>
#include <vector>

class QwtPlotCurve;

namespace wb::widgets {

QwtPlot* makePlot(QWidget* parent, const QString& name, const QString& yTitle, const QString& xTitle = QString());
/// A curve with an empty title stays out of the legend (a legend entry always has a name).
QwtPlotCurve* addCurve(QwtPlot* plot, const QString& title, const std::vector<double>& x, const std::vector<double>& y,
                       const QColor& colour, bool dashed, QwtPlot::Axis axis = QwtPlot::yLeft);
void clearCurves(QwtPlot* p);

}  // namespace wb::widgets
