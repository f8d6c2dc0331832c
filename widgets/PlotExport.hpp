// SPDX-License-Identifier: Apache-2.0
#pragma once
// Render Qwt plots into one PNG, SVG or PDF page, side by side (relative widths given).
#include <QString>
#include <vector>

class QwtPlot;

namespace wb::widgets {

/// `rows` stacks the plots instead (each row the full width). False for an unknown suffix
/// or a file that cannot be written.
bool exportPlots(const std::vector<QwtPlot*>& plots, const std::vector<double>& widths, const QString& file, bool rows = false);

}  // namespace wb::widgets
