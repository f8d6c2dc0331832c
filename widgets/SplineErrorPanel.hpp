// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QWidget>
#include <map>
#include <memory>

#include "trajectory/Study.hpp"

class QComboBox;
class QTableWidget;
class QwtPlot;
class QwtPlotCurve;

namespace wb::widgets {

/// Error along the path (or q, qd, qdd of one joint) against time for every method shown,
/// overlaid in the methods' colours, with a max / RMS table; legend entries toggle curves;
/// the plot exports to PNG/SVG/PDF and the data to CSV.
class SplineErrorPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SplineErrorPanel(QWidget* parent = nullptr);
  void setStudy(std::shared_ptr<const trajectory::StudyResult> study);

  QwtPlot* plot() const { return plot_; }
  QTableWidget* table() const { return table_; }
  QComboBox* quantityBox() const { return quantity_; }
  int curveCount() const { return static_cast<int>(curves_.size()); }
  /// Largest plotted value of a method's curve (for tests), NaN if not shown.
  double curveMax(trajectory::Method m) const;

  bool exportPlot(const QString& file);  ///< format from the suffix: png, svg or pdf
  bool exportCsv(const QString& file) const;

 private:
  void rebuild();
  std::shared_ptr<const trajectory::StudyResult> study_;
  QwtPlot* plot_ = nullptr;
  QTableWidget* table_ = nullptr;
  QComboBox *quantity_ = nullptr, *joint_ = nullptr;
  std::map<trajectory::Method, QwtPlotCurve*> curves_;
};

}  // namespace wb::widgets
