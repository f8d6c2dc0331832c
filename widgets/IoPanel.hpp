// SPDX-License-Identifier: Apache-2.0
#pragma once
// I/O panel: 16 input and output bits of the controller from a chosen first bit, named from
// a config file, as the MELFA link reports them every cycle. Outputs change only on an
// explicit action: tick the new values, press "Write outputs…", confirm the list of changes;
// the panel then shows whether the controller's read-back confirmed the write.
#include <QWidget>
#include <functional>
#include <vector>

#include "IoNames.hpp"
#include "engine/Sample.hpp"

class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace wb::widgets {

class IoPanel : public QWidget {
  Q_OBJECT
 public:
  explicit IoPanel(QWidget* parent = nullptr);

  /// Load bit names; false with `error` (the panel keeps its names).
  bool loadNames(const QString& file, QString& error);
  const IoNames& names() const { return names_; }
  void setWindow(int top);
  int window() const;
  /// Stage output `bit` (absolute number) to `on` for the next write.
  void stageOutput(int bit, bool on);
  /// The confirmation step (a dialog by default; tests replace it). Gets the change list.
  void setConfirm(std::function<bool(const QString&)> f) { confirm_ = std::move(f); }
  /// Ask for the write (confirmation first); false when nothing changes or it was declined.
  bool writeOutputs();
  const link::IoState& state() const { return state_; }
  QTableWidget* table() const { return table_; }
  QString statusText() const;

 public slots:
  void addSamples(const std::vector<wb::engine::CycleSample>& batch);
  void setConnected(bool on);

 signals:
  void windowChanged(int top);
  void writeRequested(const wb::link::IoWrite& w);

 private:
  void refresh();
  void fillNames();

  IoNames names_;
  link::IoState state_;
  QSpinBox* top_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton *write_ = nullptr, *load_ = nullptr;
  QLabel *namesLabel_ = nullptr, *status_ = nullptr;
  std::function<bool(const QString&)> confirm_;
  std::uint32_t nextId_ = 1;
  bool connected_ = false;
};

}  // namespace wb::widgets
