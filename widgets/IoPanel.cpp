// SPDX-License-Identifier: Apache-2.0
#include "IoPanel.hpp"

#include <QCheckBox>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "FileDialogs.hpp"

namespace wb::widgets {

namespace {
enum Column { kBit, kInName, kIn, kOutName, kOut, kNew, kColumns };
QTableWidgetItem* cell(const QString& text) {
  auto* it = new QTableWidgetItem(text);
  it->setFlags(it->flags() & ~Qt::ItemIsEditable);
  return it;
}
}  // namespace

IoPanel::IoPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  row->addWidget(new QLabel(tr("First bit"), this));
  top_ = new QSpinBox(this);
  top_->setObjectName(QStringLiteral("ioWindow"));
  top_->setRange(0, 65535 - 15);
  top_->setSingleStep(16);
  top_->setToolTip(tr("The 16 bits shown start here (the link reads them every cycle)"));
  row->addWidget(top_);
  namesLabel_ = new QLabel(tr("no names loaded"), this);
  row->addWidget(namesLabel_, 1);
  load_ = new QPushButton(tr("Load names…"), this);
  connect(load_, &QPushButton::clicked, this, [this] {
    const QString f = openFileName(this, QStringLiteral("io-names"), tr("I/O names"), tr("JSON (*.json)"));
    if (f.isEmpty()) return;
    QString err;
    if (!loadNames(f, err)) status_->setText(err);
  });
  row->addWidget(load_);
  outer->addLayout(row);

  table_ = new QTableWidget(16, kColumns, this);
  table_->setObjectName(QStringLiteral("ioTable"));
  table_->setHorizontalHeaderLabels({tr("bit"), tr("input"), tr("in"), tr("output"), tr("out (read back)"), tr("set to")});
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(21);
  table_->horizontalHeader()->setSectionResizeMode(kInName, QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(kOutName, QHeaderView::Stretch);
  for (int r = 0; r < 16; ++r) {
    for (int c = 0; c < kNew; ++c) table_->setItem(r, c, cell(QString()));
    auto* box = new QCheckBox(table_);
    box->setObjectName(QStringLiteral("stage%1").arg(r));
    box->setToolTip(tr("The value this output gets on the next write"));
    table_->setCellWidget(r, kNew, box);
  }
  outer->addWidget(table_, 1);
  auto* bottom = new QHBoxLayout;
  write_ = new QPushButton(tr("Write outputs…"), this);
  write_->setObjectName(QStringLiteral("writeOutputs"));
  write_->setToolTip(tr("Send the ticked values of the changed outputs once, after a confirmation"));
  connect(write_, &QPushButton::clicked, this, [this] { writeOutputs(); });
  status_ = new QLabel(tr("not connected"), this);
  status_->setObjectName(QStringLiteral("ioStatus"));
  status_->setWordWrap(true);
  bottom->addWidget(write_);
  bottom->addWidget(status_, 1);
  outer->addLayout(bottom);
  connect(top_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) {
    fillNames();
    refresh();
    emit windowChanged(v);
  });
  confirm_ = [this](const QString& changes) {
    return QMessageBox::question(this, tr("Write outputs"), tr("Change these outputs on the controller?\n\n%1").arg(changes),
                                 QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel) == QMessageBox::Yes;
  };
  fillNames();
  setConnected(false);
}

bool IoPanel::loadNames(const QString& file, QString& error) {
  if (!loadIoNames(file, names_, error)) return false;
  namesLabel_->setText(tr("names: %1").arg(QFileInfo(file).fileName()));
  fillNames();
  return true;
}

void IoPanel::setWindow(int top) { top_->setValue(top); }
int IoPanel::window() const { return top_->value(); }

void IoPanel::fillNames() {
  const int top = top_->value();
  for (int r = 0; r < 16; ++r) {
    table_->item(r, kBit)->setText(QString::number(top + r));
    table_->item(r, kInName)->setText(names_.inputs.value(top + r));
    table_->item(r, kOutName)->setText(names_.outputs.value(top + r));
  }
}

void IoPanel::stageOutput(int bit, bool on) {
  const int r = bit - top_->value();
  if (r < 0 || r >= 16) return;
  static_cast<QCheckBox*>(table_->cellWidget(r, kNew))->setChecked(on);
}

void IoPanel::setConnected(bool on) {
  connected_ = on;
  write_->setEnabled(on);
  if (!on) {
    state_ = {};
    status_->setText(tr("not connected"));
    refresh();
  }
}

void IoPanel::addSamples(const std::vector<engine::CycleSample>& batch) {
  for (auto it = batch.rbegin(); it != batch.rend(); ++it)
    if (it->flags & engine::kFeedbackOk) {
      const bool first = !state_.outputsValid && it->io.outputsValid;
      state_ = it->io;
      if (first) {  // start the staged values from what the controller has
        for (int r = 0; r < 16; ++r) static_cast<QCheckBox*>(table_->cellWidget(r, kNew))->setChecked((state_.outputs >> r) & 1u);
      }
      break;
    }
  refresh();
}

void IoPanel::refresh() {
  const bool here = state_.window == top_->value();
  for (int r = 0; r < 16; ++r) {
    auto show = [&](int col, bool valid, bool on) {
      auto* it = table_->item(r, col);
      it->setText(!here || !valid ? QStringLiteral("–") : on ? QStringLiteral("1") : QStringLiteral("0"));
      it->setTextAlignment(Qt::AlignCenter);
      it->setBackground(!here || !valid ? QColor(240, 240, 240) : on ? QColor(129, 199, 132) : QColor(255, 255, 255));
    };
    show(kIn, state_.inputsValid, (state_.inputs >> r) & 1u);
    show(kOut, state_.outputsValid, (state_.outputs >> r) & 1u);
  }
  if (connected_ && state_.writeId) status_->setText(statusText());
  else if (connected_)
    status_->setText(here && state_.inputsValid ? tr("reading bits %1..%2").arg(top_->value()).arg(top_->value() + 15)
                                                : tr("waiting for the controller's I/O report"));
}

QString IoPanel::statusText() const {
  if (!state_.writeId) return QString();
  return tr("write #%1: %2").arg(state_.writeId).arg(QString::fromLatin1(link::ioWriteStateText(state_.write)));
}

bool IoPanel::writeOutputs() {
  if (!connected_) {
    status_->setText(tr("not connected: nothing written"));
    return false;
  }
  if (!state_.outputsValid || state_.window != top_->value()) {
    status_->setText(tr("the outputs of this window have not been read back yet: nothing written"));
    return false;
  }
  if (state_.write == link::IoWriteState::Pending) {
    status_->setText(tr("the previous write is still waiting for its confirmation"));
    return false;
  }
  link::IoWrite w;
  w.top = static_cast<std::uint16_t>(top_->value());
  QStringList changes;
  for (int r = 0; r < 16; ++r) {
    const bool want = static_cast<QCheckBox*>(table_->cellWidget(r, kNew))->isChecked();
    const bool have = (state_.outputs >> r) & 1u;
    if (want == have) continue;
    w.mask = static_cast<std::uint16_t>(w.mask | (1u << r));
    if (want) w.data = static_cast<std::uint16_t>(w.data | (1u << r));
    const QString name = names_.outputs.value(w.top + r);
    changes << tr("output %1%2: %3 → %4")
                   .arg(w.top + r)
                   .arg(name.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(name))
                   .arg(have ? 1 : 0)
                   .arg(want ? 1 : 0);
  }
  if (!w.mask) {
    status_->setText(tr("no output differs from what the controller reports: nothing written"));
    return false;
  }
  if (!confirm_(changes.join(QLatin1Char('\n')))) {
    status_->setText(tr("write cancelled: nothing written"));
    return false;
  }
  w.id = nextId_++;
  emit writeRequested(w);
  status_->setText(tr("write #%1: sent, waiting for the controller").arg(w.id));
  return true;
}

}  // namespace wb::widgets
