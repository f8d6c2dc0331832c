// SPDX-License-Identifier: Apache-2.0
#include "ProgramPanel.hpp"

#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QToolButton>
#include <QTreeWidget>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>

#include "FileDialogs.hpp"
#include "Units.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/InverseKinematics.hpp"
#include "math/Rotation.hpp"
#include "program/Planner.hpp"
#include "program/ProgramFile.hpp"

namespace wb::widgets {

using program::Point;
using program::Step;

namespace {
constexpr double kDeg = 180.0 / M_PI;
constexpr int kMaxValues = 8;
const QColor kProblem(255, 205, 205), kRunning(190, 225, 255);
}  // namespace

// One edit: the program before and after (small; a whole copy keeps undo simple and exact).
class ProgramPanel::Snapshot : public QUndoCommand {
 public:
  Snapshot(ProgramPanel* p, const QString& text, program::Program before, program::Program after)
      : QUndoCommand(text), panel_(p), before_(std::move(before)), after_(std::move(after)) {}
  void redo() override { panel_->apply(after_); }
  void undo() override { panel_->apply(before_); }

 private:
  ProgramPanel* panel_;
  program::Program before_, after_;
};

ProgramPanel::ProgramPanel(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("programPanel"));
  undo_ = new QUndoStack(this);
  auto* top = new QVBoxLayout(this);

  // Files and undo.
  auto* files = new QHBoxLayout;
  auto button = [](const QString& text, const QString& name, const QString& tip) {
    auto* b = new QPushButton(text);
    b->setObjectName(name);
    b->setToolTip(tip);
    return b;
  };
  auto* newProg = button(tr("New"), QStringLiteral("programNew"), tr("An empty program for this robot"));
  auto* open = button(tr("Open..."), QStringLiteral("programOpen"), tr("Open a program file (.wbprog.json)"));
  auto* save = button(tr("Save"), QStringLiteral("programSave"), tr("Save the program"));
  auto* saveAs = button(tr("Save as..."), QStringLiteral("programSaveAs"), tr("Save the program under a new name"));
  auto* exportB = button(tr("Export..."), QStringLiteral("programExport"),
                         tr("Export MELFA-BASIC: the program in the maker's robot language for the controller"));
  auto* undoB = button(tr("Undo"), QStringLiteral("programUndo"), tr("Undo the last edit (Ctrl+Z)"));
  auto* redoB = button(tr("Redo"), QStringLiteral("programRedo"), tr("Redo (Ctrl+Shift+Z)"));
  // Two rows: the dock is narrow beside the 3D view.
  for (auto* b : {newProg, open, save, saveAs, exportB}) files->addWidget(b);
  files->addStretch();
  top->addLayout(files);
  auto* edits = new QHBoxLayout;
  edits->addWidget(undoB);
  edits->addWidget(redoB);
  edits->addStretch();
  undoButton_ = undoB;
  redoButton_ = redoB;
  connect(undo_, &QUndoStack::canUndoChanged, this, &ProgramPanel::refreshUndo);
  connect(undo_, &QUndoStack::canRedoChanged, this, &ProgramPanel::refreshUndo);
  undoB->setEnabled(false);
  redoB->setEnabled(false);
  // While a program runs its text stays as it is (the running plan, the highlighted row).
  connect(undoB, &QPushButton::clicked, this, [this] {
    if (!running()) undo_->undo();
  });
  connect(redoB, &QPushButton::clicked, this, [this] {
    if (!running()) undo_->redo();
  });
  undoB->setShortcut(QKeySequence::Undo);
  redoB->setShortcut(QKeySequence::Redo);
  connect(newProg, &QPushButton::clicked, this, [this] { (void)newProgram(); });
  connect(open, &QPushButton::clicked, this, [this] {
    const QString f = openFileName(this, QStringLiteral("program"), tr("Open program"), tr("Programs (*.wbprog.json *.json)"));
    QString err;
    if (!f.isEmpty() && !openFile(f, err)) QMessageBox::warning(this, tr("Open program"), err);
  });
  auto saveTo = [this](bool ask) {
    QString f = path_;
    if (ask || f.isEmpty())
      f = saveFileName(this, QStringLiteral("program"), tr("Save program"),
                       path_.isEmpty() ? QStringLiteral("program.wbprog.json") : path_, tr("Programs (*.wbprog.json)"));
    QString err;
    if (!f.isEmpty() && !saveFile(f, err)) QMessageBox::warning(this, tr("Save program"), err);
  };
  connect(save, &QPushButton::clicked, this, [saveTo] { saveTo(false); });
  connect(saveAs, &QPushButton::clicked, this, [saveTo] { saveTo(true); });
  connect(exportB, &QPushButton::clicked, this, &ProgramPanel::exportRequested);

  // Running: at the top, always in sight.
  auto* runRow = new QHBoxLayout;
  run_ = button(tr("Run"), QStringLiteral("programRun"), tr("Run the program from where the arm is"));
  step_ = button(tr("Step"), QStringLiteral("programStep"), tr("Run one step, then pause"));
  pause_ = button(tr("Pause"), QStringLiteral("programPause"), tr("Slow down to rest on the path; again to resume"));
  stop_ = button(tr("Stop"), QStringLiteral("programStop"), tr("Slow down to rest on the path and end the program"));
  for (auto* b : {run_, step_, pause_, stop_}) runRow->addWidget(b);
  runRow->addStretch();
  top->addLayout(runRow);
  auto* overrideRow = new QHBoxLayout;
  override_ = new QSlider(Qt::Horizontal);
  override_->setObjectName(QStringLiteral("programOverride"));
  override_->setRange(1, 100);
  override_->setValue(100);
  override_->setToolTip(tr("Speed override: share of the programmed speeds, applied along the path"));
  overrideLabel_ = new QLabel(tr("100 %"));
  overrideLabel_->setMinimumWidth(44);
  overrideRow->addWidget(new QLabel(tr("Speed override")));
  overrideRow->addWidget(override_, 1);
  overrideRow->addWidget(overrideLabel_);
  top->addLayout(overrideRow);
  state_ = new QLabel(tr("Not running"));
  state_->setObjectName(QStringLiteral("programState"));
  top->addWidget(state_);
  // Points.
  edits->insertWidget(0, new QLabel(tr("<b>Points</b>")));
  top->addLayout(edits);
  points_ = new QTableWidget(0, 4);
  points_->setObjectName(QStringLiteral("programPoints"));
  points_->setHorizontalHeaderLabels({tr("Name"), tr("Kind"), tr("Values"), tr("Configuration")});
  points_->horizontalHeader()->setStretchLastSection(true);
  points_->setSelectionBehavior(QAbstractItemView::SelectRows);
  points_->setSelectionMode(QAbstractItemView::SingleSelection);
  points_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  points_->verticalHeader()->hide();
  points_->setMinimumHeight(110);
  top->addWidget(points_);
  auto* pointButtons = new QHBoxLayout;
  teachJoint_ = button(tr("Teach joints"), QStringLiteral("programTeachJoints"),
                       tr("A joint point where the arm is now, and a joint move to it"));
  teachPose_ = button(tr("Teach pose"), QStringLiteral("programTeachPose"),
                      tr("A Cartesian point at the tool's pose now (with its configuration), and a joint move to it"));
  goTo_ = button(tr("Go to"), QStringLiteral("programGoTo"), tr("Move the arm to the selected point (a joint move)"));
  auto* rename = button(tr("Rename..."), QStringLiteral("programRename"), tr("Rename the point (the steps follow)"));
  auto* delPoint = button(tr("Delete"), QStringLiteral("programDeletePoint"), tr("Delete the point (when no step uses it)"));
  for (auto* b : {teachJoint_, teachPose_, goTo_, rename, delPoint}) pointButtons->addWidget(b);
  pointButtons->addStretch();
  top->addLayout(pointButtons);
  connect(teachJoint_, &QPushButton::clicked, this, [this] { teachHere(false); });
  connect(teachPose_, &QPushButton::clicked, this, [this] { teachHere(true); });
  connect(goTo_, &QPushButton::clicked, this, [this] {
    const int i = selectedPoint();
    if (i < 0 || !model_ || running()) return;
    const Point& p = program_.points[static_cast<std::size_t>(i)];
    Eigen::VectorXd q = p.q;
    if (p.kind == Point::Kind::Cartesian) {
      math::Transform T;
      T.R = math::rpyToRotation(p.rpy);
      T.p = p.xyz;
      const Eigen::VectorXd seed = live_.size() == model_->dof() ? Eigen::Map<const Eigen::VectorXd>(live_.constData(), live_.size())
                                                                : model_->readyPose();
      const auto ik = kinematics::solveIk(*model_, T, seed);
      if (!ik.reachable || ik.solutions.empty()) {
        emit message(tr("%1 is out of reach").arg(QString::fromStdString(p.name)));
        return;
      }
      q = ik.solutions.front().q;
    }
    if (q.size() != model_->dof()) return;
    emit goToRequested(QVector<double>(q.data(), q.data() + q.size()));
  });
  connect(rename, &QPushButton::clicked, this, &ProgramPanel::renameSelectedPoint);
  connect(delPoint, &QPushButton::clicked, this, &ProgramPanel::deleteSelectedPoint);
  auto* valueGrid = new QGridLayout;
  for (int k = 0; k < kMaxValues; ++k) {
    auto* l = new QLabel;
    auto* s = new QDoubleSpinBox;
    s->setObjectName(QStringLiteral("programValue%1").arg(k));
    s->setDecimals(2);
    s->setRange(-100000, 100000);
    s->setKeyboardTracking(false);
    valueLabels_.push_back(l);
    values_.push_back(s);
    valueGrid->addWidget(l, k / 4, 2 * (k % 4));
    valueGrid->addWidget(s, k / 4, 2 * (k % 4) + 1);
  }
  applyPoint_ = button(tr("Apply"), QStringLiteral("programApplyPoint"), tr("Set the selected point to these values"));
  valueGrid->addWidget(applyPoint_, 2, 7);
  top->addLayout(valueGrid);
  connect(applyPoint_, &QPushButton::clicked, this, &ProgramPanel::applyPointEdit);
  connect(points_, &QTableWidget::itemSelectionChanged, this, &ProgramPanel::showSelectedPoint);

  // Steps.
  top->addWidget(new QLabel(tr("<b>Steps</b> (drag to reorder)")));
  steps_ = new QTreeWidget;
  steps_->setObjectName(QStringLiteral("programSteps"));
  steps_->setColumnCount(7);
  steps_->setHeaderLabels({tr("#"), tr("Step"), tr("Target"), tr("Speed"), tr("Blend"), tr("Time"), tr("Limited by / problem")});
  steps_->setRootIsDecorated(false);
  steps_->setDragDropMode(QAbstractItemView::InternalMove);
  steps_->setSelectionMode(QAbstractItemView::SingleSelection);
  steps_->setMinimumHeight(160);
  steps_->header()->setStretchLastSection(true);
  top->addWidget(steps_, 1);
  connect(steps_->model(), &QAbstractItemModel::rowsInserted, this, [this] {
    if (!refreshing_) QTimer::singleShot(0, this, &ProgramPanel::stepsReordered);
  });
  connect(steps_, &QTreeWidget::itemDoubleClicked, this, [this] { editSelectedStep(); });
  auto* stepButtons = new QHBoxLayout;
  auto* add = new QToolButton;
  add->setObjectName(QStringLiteral("programAddStep"));
  add->setText(tr("Add step"));
  add->setPopupMode(QToolButton::InstantPopup);
  auto* addMenu = new QMenu(add);
  const std::pair<Step::Kind, QString> kinds[] = {{Step::Kind::MoveJoint, tr("Joint move to the selected point")},
                                                  {Step::Kind::MoveLinear, tr("Linear move to the selected point")},
                                                  {Step::Kind::MoveCircular, tr("Circular move (via the selected point)")},
                                                  {Step::Kind::Wait, tr("Wait")},
                                                  {Step::Kind::SetOutput, tr("Set an output")},
                                                  {Step::Kind::WaitInput, tr("Wait for an input")}};
  for (const auto& [kind, text] : kinds) addMenu->addAction(text, this, [this, k = kind] { addStep(k); });
  add->setMenu(addMenu);
  auto* editB = button(tr("Edit..."), QStringLiteral("programEditStep"), tr("Edit the selected step (or double-click it)"));
  auto* delStep = button(tr("Delete"), QStringLiteral("programDeleteStep"), tr("Delete the selected step"));
  stepButtons->addWidget(add);
  stepButtons->addWidget(editB);
  stepButtons->addWidget(delStep);
  stepButtons->addStretch();
  top->addLayout(stepButtons);
  connect(editB, &QPushButton::clicked, this, &ProgramPanel::editSelectedStep);
  connect(delStep, &QPushButton::clicked, this, &ProgramPanel::deleteSelectedStep);
  summary_ = new QLabel;
  summary_->setObjectName(QStringLiteral("programSummary"));
  summary_->setWordWrap(true);
  top->addWidget(summary_);

  connect(run_, &QPushButton::clicked, this, [this] { emit runRequested(false); });
  connect(step_, &QPushButton::clicked, this, [this] {
    if (runner_ && runner_->state() == program::RunState::Paused) {
      runner_->setStepMode(true);
      runner_->resume();
    } else {
      emit runRequested(true);
    }
  });
  connect(pause_, &QPushButton::clicked, this, [this] {
    if (!runner_) return;
    const auto s = runner_->state();
    if (s == program::RunState::Paused || s == program::RunState::Pausing) {
      runner_->setStepMode(false);
      runner_->resume();
    } else {
      runner_->pause();
    }
  });
  connect(stop_, &QPushButton::clicked, this, [this] {
    if (runner_) runner_->stop();
  });
  connect(override_, &QSlider::valueChanged, this, [this](int v) {
    overrideLabel_->setText(tr("%1 %").arg(v));
    if (runner_) runner_->setOverride(v / 100.0);
  });

  replan_.setSingleShot(true);
  replan_.setInterval(120);
  connect(&replan_, &QTimer::timeout, this, &ProgramPanel::replan);
  poll_.setInterval(100);
  connect(&poll_, &QTimer::timeout, this, &ProgramPanel::refreshRun);
  refreshPoints();
  refreshSteps();
  refreshRun();
}

ProgramPanel::~ProgramPanel() = default;

void ProgramPanel::setRobot(std::shared_ptr<const model::RobotModel> m) {
  model_ = std::move(m);
  if (model_ && program_.points.empty() && program_.steps.empty()) program_.robot = model_->name;
  refreshPoints();
  replan();
}

void ProgramPanel::setLiveJoints(const QVector<double>& q) { live_ = q; }

void ProgramPanel::setMotionAllowed(bool allowed, const QString& why) {
  motionAllowed_ = allowed;
  motionWhy_ = why;
  refreshRun();
}

void ProgramPanel::setProgram(const program::Program& p, const QString& path) {
  edit(tr("Open %1").arg(path.isEmpty() ? tr("program") : path), p);
  path_ = path;
}

bool ProgramPanel::openFile(const QString& path, QString& error) {
  if (running()) {
    error = tr("%1: not opened: a program is running (stop it first)").arg(path);
    return false;
  }
  try {
    const program::Program p = program::loadProgram(path.toStdString());
    setProgram(p, path);
    undo_->setClean();
    rememberDialogDir(QStringLiteral("program"), path);
    return true;
  } catch (const program::ProgramError& e) {
    error = QString::fromStdString(e.what());
    return false;
  }
}

bool ProgramPanel::saveFile(const QString& path, QString& error) {
  std::string err;
  if (!program::saveProgram(program_, path.toStdString(), err)) {
    error = QString::fromStdString(err);
    return false;
  }
  path_ = path;
  undo_->setClean();
  rememberDialogDir(QStringLiteral("program"), path);
  emit message(tr("Program saved to %1").arg(path));
  return true;
}

bool ProgramPanel::modified() const { return !undo_->isClean(); }

bool ProgramPanel::newProgram() {
  program::Program p;
  p.robot = model_ ? model_->name : program_.robot;
  if (running()) {
    edit(tr("New program"), p);  // refused, and says why
    return false;
  }
  edit(tr("New program"), p);
  path_.clear();
  return true;
}

void ProgramPanel::edit(const QString& what, const program::Program& after) {
  if (running()) {  // a drag may already have moved a row: show the program as it is
    refreshPoints();
    refreshSteps();
    emit message(tr("The program is running: stop it before editing"));
    return;
  }
  undo_->push(new Snapshot(this, what, program_, after));
}

bool ProgramPanel::running() const {
  if (!runner_) return false;  // handed to the engine and not ended (Idle: not taken over yet)
  const program::RunState st = runner_->state();
  return st != program::RunState::Done && st != program::RunState::Stopped && st != program::RunState::Failed;
}

void ProgramPanel::refreshUndo() {
  if (!undoButton_) return;
  undoButton_->setEnabled(!running() && undo_->canUndo());
  redoButton_->setEnabled(!running() && undo_->canRedo());
}

void ProgramPanel::apply(const program::Program& p) {
  program_ = p;
  refreshPoints();
  refreshSteps();
  replan_.start();
}

void ProgramPanel::replan() {
  if (!model_) return;
  program::PlanOptions o;
  plan_ = std::make_shared<const program::Plan>(program::planProgram(program_, *model_, {}, o));
  refreshSteps();
  emit planChanged(plan_);
}

QString ProgramPanel::newPointName() const {
  for (int k = 1;; ++k) {
    const std::string n = "P" + std::to_string(k);
    if (!program_.find(n)) return QString::fromStdString(n);
  }
}

bool ProgramPanel::teachHere(bool cartesian, bool addMove) {
  if (!model_ || live_.size() != model_->dof()) {
    emit message(tr("Teach here: no arm position yet (connect the engine)"));
    return false;
  }
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(live_.constData(), live_.size());
  Point p;
  p.name = newPointName().toStdString();
  if (cartesian) {
    const math::Transform T = kinematics::toolPose(*model_, q);
    p.kind = Point::Kind::Cartesian;
    p.xyz = T.p;
    p.rpy = math::rotationToRpy(T.R);
    // The configuration the arm is in now, so the point is reached the same way.
    const auto ik = kinematics::solveIk(*model_, T, q);
    if (!ik.solutions.empty() && !ik.solutions.front().shoulder.empty() &&
        (ik.solutions.front().q - q).cwiseAbs().maxCoeff() < 1e-3)
      p.config = {ik.solutions.front().shoulder, ik.solutions.front().elbow, ik.solutions.front().wrist};
  } else {
    p.kind = Point::Kind::Joint;
    p.q = q;
  }
  program::Program after = program_;
  if (after.robot.empty()) after.robot = model_->name;
  after.points.push_back(p);
  if (addMove) {
    Step s;
    s.kind = Step::Kind::MoveJoint;
    s.to = p.name;
    after.steps.push_back(s);
  }
  edit(tr("Teach %1").arg(QString::fromStdString(p.name)), after);
  points_->selectRow(static_cast<int>(program_.points.size()) - 1);
  return true;
}

void ProgramPanel::addStep(Step::Kind kind) {
  Step s;
  s.kind = kind;
  const int sel = selectedPoint();
  const std::string point = sel >= 0 ? program_.points[static_cast<std::size_t>(sel)].name
                                     : (program_.points.empty() ? std::string() : program_.points.back().name);
  if (s.isMove()) {
    if (point.empty()) {
      emit message(tr("Add a point first (Teach joints or Teach pose)"));
      return;
    }
    s.to = point;
    if (kind == Step::Kind::MoveCircular) {
      s.via = point;  // the selected point is passed through; the end is chosen in Edit
      s.to = program_.points.front().name;
    }
  } else if (kind == Step::Kind::Wait) {
    s.seconds = 0.5;
  } else if (kind == Step::Kind::WaitInput) {
    s.seconds = 10;
  }
  program::Program after = program_;
  const int at = selectedStep() >= 0 ? selectedStep() + 1 : static_cast<int>(after.steps.size());
  after.steps.insert(after.steps.begin() + at, s);
  edit(tr("Add %1").arg(QString::fromLatin1(program::stepKindName(kind))), after);
  if (auto* it = steps_->topLevelItem(at)) steps_->setCurrentItem(it);
}

void ProgramPanel::deleteSelectedStep() {
  const int i = selectedStep();
  if (i < 0) return;
  program::Program after = program_;
  after.steps.erase(after.steps.begin() + i);
  edit(tr("Delete step %1").arg(i + 1), after);
}

void ProgramPanel::moveStep(int from, int to) {
  const int n = static_cast<int>(program_.steps.size());
  if (from < 0 || from >= n || to < 0 || to >= n || from == to) return;
  program::Program after = program_;
  const Step s = after.steps[static_cast<std::size_t>(from)];
  after.steps.erase(after.steps.begin() + from);
  after.steps.insert(after.steps.begin() + to, s);
  edit(tr("Move step %1 to %2").arg(from + 1).arg(to + 1), after);
}

void ProgramPanel::stepsReordered() {
  // After a drag: the items carry their old index; their new order is the program's.
  std::vector<Step> order;
  bool changed = false;
  for (int r = 0; r < steps_->topLevelItemCount(); ++r) {
    const int old = steps_->topLevelItem(r)->data(0, Qt::UserRole).toInt();
    if (old < 0 || old >= static_cast<int>(program_.steps.size())) return refreshSteps();
    changed |= old != r;
    order.push_back(program_.steps[static_cast<std::size_t>(old)]);
  }
  if (!changed || order.size() != program_.steps.size()) return refreshSteps();
  program::Program after = program_;
  after.steps = order;
  edit(tr("Reorder steps"), after);
}

int ProgramPanel::selectedPoint() const {
  const auto rows = points_->selectionModel() ? points_->selectionModel()->selectedRows() : QModelIndexList();
  return rows.isEmpty() ? -1 : rows.front().row();
}

int ProgramPanel::selectedStep() const {
  const QTreeWidgetItem* it = steps_->currentItem();
  return it ? steps_->indexOfTopLevelItem(const_cast<QTreeWidgetItem*>(it)) : -1;
}

void ProgramPanel::refreshPoints() {
  const int keep = selectedPoint();
  refreshing_ = true;
  points_->setRowCount(static_cast<int>(program_.points.size()));
  for (int r = 0; r < points_->rowCount(); ++r) {
    const Point& p = program_.points[static_cast<std::size_t>(r)];
    QString values, config;
    if (p.kind == Point::Kind::Joint) {
      QStringList v;
      for (Eigen::Index k = 0; k < p.q.size(); ++k) {
        const bool prismatic = model_ && k < model_->dof() && !model_->joints[static_cast<std::size_t>(k)].revolute();
        v << (prismatic ? mm(p.q[k]) : fixed(p.q[k] * kDeg, 1));
      }
      values = v.join(QStringLiteral(", ")) + tr(" °");
    } else {
      values = tr("%1, %2, %3 mm; %4, %5, %6 °")
                   .arg(fixed(p.xyz.x() * 1e3, 1), fixed(p.xyz.y() * 1e3, 1), fixed(p.xyz.z() * 1e3, 1), fixed(p.rpy.x() * kDeg, 1),
                        fixed(p.rpy.y() * kDeg, 1), fixed(p.rpy.z() * kDeg, 1));
      config = p.config.empty() ? tr("nearest") : QString::fromStdString(p.config.shoulder + " " + p.config.elbow + " " + p.config.wrist).trimmed();
    }
    const QString cells[] = {QString::fromStdString(p.name), p.kind == Point::Kind::Joint ? tr("joints") : tr("pose"), values, config};
    for (int c = 0; c < 4; ++c) {
      auto* it = points_->item(r, c);
      if (!it) points_->setItem(r, c, it = new QTableWidgetItem);
      it->setText(cells[c]);
    }
  }
  refreshing_ = false;
  if (keep >= 0 && keep < points_->rowCount()) points_->selectRow(keep);
  points_->resizeColumnsToContents();
  showSelectedPoint();
}

void ProgramPanel::showSelectedPoint() {
  const int i = selectedPoint();
  const Point* p = i >= 0 ? &program_.points[static_cast<std::size_t>(i)] : nullptr;
  int shown = 0;
  if (p && p->kind == Point::Kind::Joint) {
    shown = static_cast<int>(std::min<Eigen::Index>(p->q.size(), kMaxValues));
    for (int k = 0; k < shown; ++k) {
      const bool prismatic = model_ && k < model_->dof() && !model_->joints[static_cast<std::size_t>(k)].revolute();
      valueLabels_[k]->setText(model_ && k < model_->dof() ? QString::fromStdString(model_->joints[static_cast<std::size_t>(k)].name)
                                                           : QStringLiteral("J%1").arg(k + 1));
      values_[k]->setSuffix(prismatic ? tr(" mm") : tr(" °"));
      values_[k]->setValue(p->q[k] * (prismatic ? 1e3 : kDeg));
    }
  } else if (p) {
    shown = 6;
    const QString names[] = {tr("x"), tr("y"), tr("z"), tr("roll"), tr("pitch"), tr("yaw")};
    const double v[] = {p->xyz.x() * 1e3, p->xyz.y() * 1e3, p->xyz.z() * 1e3, p->rpy.x() * kDeg, p->rpy.y() * kDeg, p->rpy.z() * kDeg};
    for (int k = 0; k < 6; ++k) {
      valueLabels_[k]->setText(names[k]);
      values_[k]->setSuffix(k < 3 ? tr(" mm") : tr(" °"));
      values_[k]->setValue(v[k]);
    }
  }
  for (int k = 0; k < kMaxValues; ++k) {
    valueLabels_[k]->setVisible(k < shown);
    values_[k]->setVisible(k < shown);
  }
  applyPoint_->setEnabled(p != nullptr);
  goTo_->setEnabled(p != nullptr && motionAllowed_ && !running());
}

void ProgramPanel::applyPointEdit() {
  const int i = selectedPoint();
  if (i < 0) return;
  program::Program after = program_;
  Point& p = after.points[static_cast<std::size_t>(i)];
  if (p.kind == Point::Kind::Joint) {
    for (Eigen::Index k = 0; k < p.q.size() && k < kMaxValues; ++k) {
      const bool prismatic = model_ && k < model_->dof() && !model_->joints[static_cast<std::size_t>(k)].revolute();
      p.q[k] = values_[static_cast<int>(k)]->value() / (prismatic ? 1e3 : kDeg);
    }
  } else {
    p.xyz = {values_[0]->value() / 1e3, values_[1]->value() / 1e3, values_[2]->value() / 1e3};
    p.rpy = {values_[3]->value() / kDeg, values_[4]->value() / kDeg, values_[5]->value() / kDeg};
  }
  edit(tr("Edit %1").arg(QString::fromStdString(p.name)), after);
}

void ProgramPanel::renameSelectedPoint() {
  const int i = selectedPoint();
  if (i < 0) return;
  const std::string old = program_.points[static_cast<std::size_t>(i)].name;
  bool ok = false;
  const QString name = QInputDialog::getText(this, tr("Rename point"), tr("New name:"), QLineEdit::Normal,
                                             QString::fromStdString(old), &ok).trimmed();
  if (!ok || name.isEmpty() || name.toStdString() == old) return;
  if (program_.find(name.toStdString())) {
    QMessageBox::warning(this, tr("Rename point"), tr("A point named %1 exists already.").arg(name));
    return;
  }
  program::Program after = program_;
  after.points[static_cast<std::size_t>(i)].name = name.toStdString();
  for (Step& s : after.steps) {
    if (s.to == old) s.to = name.toStdString();
    if (s.via == old) s.via = name.toStdString();
  }
  edit(tr("Rename %1 to %2").arg(QString::fromStdString(old), name), after);
}

void ProgramPanel::deleteSelectedPoint() {
  const int i = selectedPoint();
  if (i < 0) return;
  const std::string name = program_.points[static_cast<std::size_t>(i)].name;
  QStringList users;
  for (std::size_t k = 0; k < program_.steps.size(); ++k)
    if (program_.steps[k].to == name || program_.steps[k].via == name) users << QString::number(k + 1);
  if (!users.isEmpty()) {
    QMessageBox::information(this, tr("Delete point"),
                             tr("%1 is used by step %2; delete or change those steps first.")
                                 .arg(QString::fromStdString(name), users.join(QStringLiteral(", "))));
    return;
  }
  program::Program after = program_;
  after.points.erase(after.points.begin() + i);
  edit(tr("Delete %1").arg(QString::fromStdString(name)), after);
}

QString ProgramPanel::stepText(const Step& s) const {
  switch (s.kind) {
    case Step::Kind::MoveJoint: return tr("joint move");
    case Step::Kind::MoveLinear: return tr("linear move");
    case Step::Kind::MoveCircular: return tr("circular via %1").arg(QString::fromStdString(s.via));
    case Step::Kind::Wait: return tr("wait %1 s").arg(s.seconds);
    case Step::Kind::SetOutput: return tr("output %1 = %2").arg(s.bit).arg(s.value);
    case Step::Kind::WaitInput:
      return s.seconds > 0 ? tr("wait for input %1 = %2 (at most %3 s)").arg(s.bit).arg(s.value).arg(s.seconds)
                           : tr("wait for input %1 = %2").arg(s.bit).arg(s.value);
  }
  return QString();
}

void ProgramPanel::refreshSteps() {
  const int keep = selectedStep();
  refreshing_ = true;
  steps_->clear();
  for (std::size_t k = 0; k < program_.steps.size(); ++k) {
    const Step& s = program_.steps[k];
    auto* it = new QTreeWidgetItem;
    it->setData(0, Qt::UserRole, static_cast<int>(k));
    it->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsDragEnabled);  // not a drop target: no nesting
    it->setText(0, QString::number(k + 1));
    it->setText(1, stepText(s));
    it->setText(2, QString::fromStdString(s.to));
    if (s.kind == Step::Kind::MoveJoint) it->setText(3, tr("%1 %").arg(s.speed * 100, 0, 'f', 0));
    else if (s.isMove()) it->setText(3, tr("%1 mm/s").arg(s.speedMps * 1e3, 0, 'f', 0));
    if (s.isMove()) it->setText(4, s.blendM > 0 ? mm(s.blendM) : tr("fine"));
    const program::StepPlan* sp = plan_ ? plan_->step(static_cast<int>(k)) : nullptr;
    QString why;
    QStringList tips;
    bool bad = false;
    if (plan_)
      for (const auto& pr : plan_->problems)
        if (pr.step == static_cast<int>(k)) {
          why = QString::fromStdString(pr.reason);
          bad = true;
        }
    if (sp) {
      if (plan_->ok()) it->setText(5, tr("%1 s").arg(sp->estimated(), 0, 'f', 2));
      if (!bad && !sp->limitedBy.empty()) why = QString::fromStdString(sp->limitedBy.front());
      for (const auto& n : sp->notes) tips << QString::fromStdString(n);
      for (const auto& l : sp->limitedBy) tips << tr("limited by %1").arg(QString::fromStdString(l));
    }
    it->setText(6, why);
    if (!tips.isEmpty())
      for (int c = 0; c < 7; ++c) it->setToolTip(c, tips.join(QLatin1Char('\n')));
    if (bad)
      for (int c = 0; c < 7; ++c) it->setBackground(c, kProblem);
    else if (static_cast<int>(k) == highlighted_)
      for (int c = 0; c < 7; ++c) it->setBackground(c, kRunning);
    steps_->addTopLevelItem(it);
  }
  for (int c = 0; c < 6; ++c) steps_->resizeColumnToContents(c);
  refreshing_ = false;
  if (keep >= 0 && keep < steps_->topLevelItemCount()) steps_->setCurrentItem(steps_->topLevelItem(keep));
  if (!plan_) {
    summary_->setText(tr("No robot"));
  } else if (program_.steps.empty()) {
    summary_->setText(tr("An empty program: teach points (jog the arm there, then Teach) and add steps."));
  } else if (!plan_->ok()) {
    const auto& pr = plan_->problems.front();
    summary_->setText(tr("<span style='color:#c62828'><b>%n problem(s):</b></span> %1", nullptr,
                         static_cast<int>(plan_->problems.size()))
                          .arg(QString::fromStdString(pr.text()).toHtmlEscaped()));
  } else {
    summary_->setText(tr("%n step(s), cycle time %1 s from the first point", nullptr, static_cast<int>(program_.steps.size()))
                          .arg(plan_->estimated, 0, 'f', 2));
  }
  refreshRun();
}

void ProgramPanel::editSelectedStep() {
  const int i = selectedStep();
  if (i < 0) return;
  Step s = program_.steps[static_cast<std::size_t>(i)];
  QDialog d(this);
  d.setWindowTitle(tr("Step %1").arg(i + 1));
  auto* form = new QFormLayout(&d);
  QComboBox *to = nullptr, *via = nullptr;
  QDoubleSpinBox *speed = nullptr, *blend = nullptr, *seconds = nullptr;
  QSpinBox *bit = nullptr, *value = nullptr;
  auto pointBox = [&](const std::string& current) {
    auto* c = new QComboBox;
    for (const Point& p : program_.points) c->addItem(QString::fromStdString(p.name));
    c->setCurrentText(QString::fromStdString(current));
    return c;
  };
  if (s.isMove()) {
    if (s.kind == Step::Kind::MoveCircular) form->addRow(tr("Via"), via = pointBox(s.via));
    form->addRow(tr("To"), to = pointBox(s.to));
    speed = new QDoubleSpinBox;
    if (s.kind == Step::Kind::MoveJoint) {
      speed->setRange(1, 100);
      speed->setSuffix(tr(" % of the joint limits"));
      speed->setValue(s.speed * 100);
    } else {
      speed->setRange(0.1, 10000);
      speed->setDecimals(1);
      speed->setSuffix(tr(" mm/s"));
      speed->setValue(s.speedMps * 1e3);
    }
    form->addRow(tr("Speed"), speed);
    blend = new QDoubleSpinBox;
    blend->setRange(0, 1000);
    blend->setDecimals(1);
    blend->setSuffix(tr(" mm"));
    blend->setSpecialValueText(tr("fine (stop at the point)"));
    blend->setValue(s.blendM * 1e3);
    form->addRow(tr("Blend radius"), blend);
  } else if (s.kind == Step::Kind::Wait) {
    seconds = new QDoubleSpinBox;
    seconds->setRange(0, 86400);
    seconds->setDecimals(3);
    seconds->setSuffix(tr(" s"));
    seconds->setValue(s.seconds);
    form->addRow(tr("Wait"), seconds);
  } else {
    bit = new QSpinBox;
    bit->setRange(0, program::kMaxIoBit);
    bit->setValue(s.bit);
    value = new QSpinBox;
    value->setRange(0, 1);
    value->setValue(s.value);
    form->addRow(s.kind == Step::Kind::SetOutput ? tr("Output bit") : tr("Input bit"), bit);
    form->addRow(tr("Value"), value);
    if (s.kind == Step::Kind::WaitInput) {
      seconds = new QDoubleSpinBox;
      seconds->setRange(0, 86400);
      seconds->setSuffix(tr(" s"));
      seconds->setSpecialValueText(tr("none (wait for ever)"));
      seconds->setValue(s.seconds);
      form->addRow(tr("Timeout"), seconds);
    }
  }
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &d, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &d, &QDialog::reject);
  if (d.exec() != QDialog::Accepted) return;
  if (to) s.to = to->currentText().toStdString();
  if (via) s.via = via->currentText().toStdString();
  if (speed) (s.kind == Step::Kind::MoveJoint ? s.speed : s.speedMps) = speed->value() / (s.kind == Step::Kind::MoveJoint ? 100 : 1e3);
  if (blend) s.blendM = blend->value() / 1e3;
  if (seconds) s.seconds = seconds->value();
  if (bit) s.bit = bit->value();
  if (value) s.value = value->value();
  program::Program after = program_;
  after.steps[static_cast<std::size_t>(i)] = s;
  edit(tr("Edit step %1").arg(i + 1), after);
}

void ProgramPanel::setRunner(std::shared_ptr<program::ProgramRun> runner) {
  runner_ = std::move(runner);
  if (runner_) ended_.clear();
  if (runner_) runner_->setOverride(speedOverride());
  refreshRun();
  if (runner_) poll_.start();
}

void ProgramPanel::endRun(const QString& why) {
  if (!runner_) return;
  const auto st = runner_->state();
  const bool active = st != program::RunState::Done && st != program::RunState::Stopped && st != program::RunState::Failed;
  const int slot = runner_->currentSlot();
  const auto& plan = runner_->plan();
  const QString where = slot >= 0 && slot < static_cast<int>(plan.steps.size())
                            ? (plan.steps[static_cast<std::size_t>(slot)].index < 0
                                   ? tr("the move to the first point")
                                   : tr("step %1").arg(plan.steps[static_cast<std::size_t>(slot)].index + 1))
                            : tr("its start");
  const bool failed = st == program::RunState::Failed;
  const QString failure = QString::fromLatin1(program::runFailureText(runner_->failure()));
  runner_.reset();
  poll_.stop();
  highlighted_ = -1;
  refreshSteps();
  // Kept until the next run: why it ended is what the operator needs to see.
  if (active) ended_ = tr("Ended at %1: %2").arg(where, why);
  else if (failed) ended_ = tr("Failed: %1 (%2)").arg(failure, why);
  if (!ended_.isEmpty()) state_->setText(ended_);
  refreshRun();
}

double ProgramPanel::speedOverride() const { return override_->value() / 100.0; }

void ProgramPanel::refreshRun() {
  if (!run_) return;
  const program::RunState st = runner_ ? runner_->state() : program::RunState::Idle;
  const bool active = runner_ && st != program::RunState::Done && st != program::RunState::Stopped &&
                      st != program::RunState::Failed && st != program::RunState::Idle;
  const bool runnable = plan_ && plan_->ok() && !program_.steps.empty();
  run_->setEnabled(!active && motionAllowed_ && runnable);
  step_->setEnabled(motionAllowed_ && runnable && (!active || st == program::RunState::Paused));
  pause_->setEnabled(active && motionAllowed_);
  stop_->setEnabled(active);
  pause_->setText(st == program::RunState::Paused || st == program::RunState::Pausing ? tr("Resume") : tr("Pause"));
  const QString why = !motionAllowed_ ? motionWhy_ : !runnable ? tr("The program has problems (see the red rows)") : QString();
  run_->setToolTip(why.isEmpty() ? tr("Run the program from where the arm is") : why);
  teachJoint_->setEnabled(!live_.isEmpty());
  teachPose_->setEnabled(!live_.isEmpty());
  goTo_->setEnabled(selectedPoint() >= 0 && motionAllowed_ && !active);
  int row = -1;
  refreshUndo();
  if (!runner_) {
    state_->setText(!ended_.isEmpty() ? ended_ : motionAllowed_ ? tr("Not running") : tr("Not running: %1").arg(motionWhy_));
  } else {
    const auto& plan = runner_->plan();
    const int slot = runner_->currentSlot();
    const program::StepPlan* sp = slot >= 0 && slot < static_cast<int>(plan.steps.size()) ? &plan.steps[static_cast<std::size_t>(slot)] : nullptr;
    if (sp && active) row = sp->index;
    const QString where = !sp ? QString()
                          : sp->index < 0 ? tr("the move to %1").arg(QString::fromStdString(sp->point))
                                          : tr("step %1 of %2").arg(sp->index + 1).arg(plan.program.steps.size());
    QString text;
    switch (st) {
      case program::RunState::Failed: text = tr("Failed: %1").arg(QString::fromLatin1(program::runFailureText(runner_->failure()))); break;
      case program::RunState::Done: text = tr("Done (%1 s planned)").arg(plan.estimated, 0, 'f', 2); break;
      case program::RunState::Stopped: text = tr("Stopped at %1, at rest on the path").arg(where); break;
      case program::RunState::Paused: text = tr("Paused at %1").arg(where); break;
      default:
        text = tr("%1 %2 · %3 s of %4 s · %5 % speed")
                   .arg(QString::fromLatin1(program::runStateName(st)), where)
                   .arg(runner_->planTime(), 0, 'f', 2)
                   .arg(plan.estimated, 0, 'f', 2)
                   .arg(runner_->rate() * 100, 0, 'f', 0);
    }
    if (!motionAllowed_ && active) text = tr("Held: %1 (%2)").arg(motionWhy_, text);
    state_->setText(text);
    if (!active) poll_.stop();
  }
  if (row != highlighted_) {
    highlighted_ = row;
    refreshing_ = true;
    for (int r = 0; r < steps_->topLevelItemCount(); ++r) {
      auto* it = steps_->topLevelItem(r);
      const bool bad = it->background(0).color() == kProblem;
      if (bad) continue;
      for (int c = 0; c < 7; ++c) it->setBackground(c, r == row ? QBrush(kRunning) : QBrush());
    }
    refreshing_ = false;
  }
}

}  // namespace wb::widgets
