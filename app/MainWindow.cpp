// SPDX-License-Identifier: Apache-2.0
#include "MainWindow.hpp"

#include <QAction>
#include <QDateTime>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>

#include "qt/ArmStateSource.hpp"
#include "qt/EngineController.hpp"
#include "qt/Logging.hpp"
#include "CameraPanel.hpp"
#include "IdentificationPanel.hpp"
#include "ident/Workflow.hpp"
#include <nlohmann/json.hpp>
#include "ControllerExplorerPanel.hpp"
#include "VisionBridge.hpp"
#include "nmpc/LiveNmpc.hpp"
#include "JitterPanel.hpp"
#include "JogPanel.hpp"
#include "ProgramBridge.hpp"
#include "ProgramPanel.hpp"
#include "ReplayPanel.hpp"
#include "SessionKeeper.hpp"
#include "engine/MoveTo.hpp"
#include "engine/TrajectoryRun.hpp"
#include "ArmView.hpp"
#include "JointPanel.hpp"
#include "PoseText.hpp"
#include "SplineErrorPanel.hpp"
#include "TrajectoryPanel.hpp"
#include "ServoMonitorPanel.hpp"
#include "IoPanel.hpp"
#include "EncoderPanel.hpp"
#include "util/SearchPath.hpp"
#include "FileDialogs.hpp"
#include "UrdfChainDialog.hpp"
#include "model/RobotLoader.hpp"
#include "model/RobotSpec.hpp"
#include "model/ToolSpec.hpp"
#include "StopGuard.hpp"

#include <QDesktopServices>
#include <QPushButton>
#include <QGuiApplication>
#include <QScreen>
#include <QToolButton>
#include <QUrl>
#include <opencv2/core/version.hpp>
#include <qwt_global.h>
#include <vtkVersion.h>
#include <algorithm>
#include <iterator>
#include "kinematics/ForwardKinematics.hpp"
#include "model/ModelError.hpp"

namespace wb::app {

namespace {
// Every dock: object name (QSettings' layout and --panel use it), title, area.
struct DockSpec {
  const char* name;
  const char* title;
  Qt::DockWidgetArea area;
};
constexpr DockSpec kDocks[] = {
    {"joints", QT_TRANSLATE_NOOP("MainWindow", "Joints"), Qt::LeftDockWidgetArea},
    {"trajectory", QT_TRANSLATE_NOOP("MainWindow", "Trajectory"), Qt::LeftDockWidgetArea},
    {"jog", QT_TRANSLATE_NOOP("MainWindow", "Jog"), Qt::LeftDockWidgetArea},
    {"program", QT_TRANSLATE_NOOP("MainWindow", "Program"), Qt::LeftDockWidgetArea},
    {"spline_errors", QT_TRANSLATE_NOOP("MainWindow", "Spline errors"), Qt::BottomDockWidgetArea},
    {"jitter", QT_TRANSLATE_NOOP("MainWindow", "Jitter"), Qt::BottomDockWidgetArea},
    {"controllers", QT_TRANSLATE_NOOP("MainWindow", "Controllers"), Qt::BottomDockWidgetArea},
    {"cameras", QT_TRANSLATE_NOOP("MainWindow", "Cameras"), Qt::BottomDockWidgetArea},
    {"identification", QT_TRANSLATE_NOOP("MainWindow", "Identification"), Qt::BottomDockWidgetArea},
    {"servo", QT_TRANSLATE_NOOP("MainWindow", "Servo monitor"), Qt::BottomDockWidgetArea},
    {"io", QT_TRANSLATE_NOOP("MainWindow", "I/O"), Qt::BottomDockWidgetArea},
    {"encoders", QT_TRANSLATE_NOOP("MainWindow", "Encoders"), Qt::BottomDockWidgetArea},
    {"replay", QT_TRANSLATE_NOOP("MainWindow", "Replay"), Qt::BottomDockWidgetArea},
};
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("Tracking Workbench"));  // updateTitle() once a robot is loaded
  armView_ = new widgets::ArmView(this);
  setCentralWidget(armView_);
  buildDocks();
  vision_ = new VisionBridge(cameraPanel_, armView_, this);
  engine_ = new coreqt::EngineController(this);
  programs_ = new ProgramBridge(this, programPanel_, armView_, engine_);
  sessions_ = new SessionKeeper(this);
  defaults_.explorer = explorerPanel_->setup();
  defaults_.identification = identPanel_->setup();
  defaults_.cameras = captureSession().cameras;
  buildMenus();
  buildToolbar();
  wireEngine();
  wirePanels();
  restoreLayout();
}

void MainWindow::buildDocks() {
  jointPanel_ = new widgets::JointPanel;
  trajectoryPanel_ = new widgets::TrajectoryPanel;
  jogPanel_ = new widgets::JogPanel;
  splineErrorPanel_ = new widgets::SplineErrorPanel;
  jitterPanel_ = new widgets::JitterPanel;
  explorerPanel_ = new widgets::ControllerExplorerPanel;
  cameraPanel_ = new widgets::CameraPanel;
  identPanel_ = new widgets::IdentificationPanel;
  servoPanel_ = new widgets::ServoMonitorPanel;
  ioPanel_ = new widgets::IoPanel;
  encoderPanel_ = new widgets::EncoderPanel;
  programPanel_ = new widgets::ProgramPanel;
  replayPanel_ = new widgets::ReplayPanel;
  QWidget* panels[] = {jointPanel_,    trajectoryPanel_, jogPanel_,   programPanel_, splineErrorPanel_,
                       jitterPanel_,   explorerPanel_,   cameraPanel_, identPanel_,  servoPanel_,
                       ioPanel_,       encoderPanel_,    replayPanel_};
  static_assert(std::size(kDocks) == 13, "a panel per dock");
  // The left column runs the full height; the bottom docks share the width right of it.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  QDockWidget* firstIn[2] = {nullptr, nullptr};
  for (std::size_t k = 0; k < std::size(kDocks); ++k) {
    const DockSpec& d = kDocks[k];
    // Inside a scroll area every panel can be made small; the 3D view keeps the room.
    auto* scroll = new QScrollArea;
    scroll->setWidget(panels[k]);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    auto* dock = new QDockWidget(tr(d.title), this);
    dock->setObjectName(QStringLiteral("dock_") + QLatin1String(d.name));
    dock->setWidget(scroll);
    addDockWidget(d.area, dock);
    QDockWidget*& first = firstIn[d.area == Qt::LeftDockWidgetArea ? 0 : 1];
    if (first) tabifyDockWidget(first, dock);
    else first = dock;
    docks_.push_back(dock);
  }
  for (QDockWidget* first : firstIn)
    if (first) first->raise();
}

QStringList MainWindow::dockNames() const {
  QStringList out;
  for (const auto* d : docks_) out << d->objectName();
  return out;
}

void MainWindow::buildMenus() {
  auto* fileMenu = menuBar()->addMenu(tr("&File"));
  sessions_->addMenuActions(fileMenu);
  fileMenu->addSeparator();
  QAction* open = fileMenu->addAction(tr("&Open robot file..."), this, &MainWindow::openRobotFile);
  open->setShortcut(QKeySequence::Open);
  fileMenu->addAction(tr("&Tool and payload..."), this, &MainWindow::editTool);
  fileMenu->addAction(tr("Open &recording..."), this, [this] {
    const QString p = widgets::openFileName(this, QStringLiteral("recording"), tr("Open recording"),
                                            tr("Recordings (*.csv);;All files (*)"));
    if (p.isEmpty()) return;
    raisePanel(QStringLiteral("replay"));
    if (!replayPanel_->openFile(p)) statusBar()->showMessage(tr("A recording is still being read"), 5000);
  });
  fileMenu->addSeparator();
  QAction* quit = fileMenu->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
  viewMenu_ = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* d : docks_) viewMenu_->addAction(d->toggleViewAction());
  viewMenu_->addSeparator();
  viewMenu_->addAction(tr("&Reset 3D view"), armView_, &widgets::ArmView::resetView);
  helpMenu_ = menuBar()->addMenu(tr("&Help"));
  helpMenu_->addAction(tr("&User manual"), this, [this] {
    const QString path = manualPath();
    if (path.isEmpty() || !QDesktopServices::openUrl(QUrl::fromLocalFile(path)))
      QMessageBox::information(this, tr("User manual"),
                               path.isEmpty() ? tr("The user manual (README.md) was not found next to the program.")
                                              : tr("No program is set up to open %1; open it by hand.").arg(path));
  });
  QAction* keys = helpMenu_->addAction(tr("&Keyboard shortcuts"), this,
                                       [this] { QMessageBox::information(this, tr("Keyboard shortcuts"), shortcutsText()); });
  keys->setShortcut(QKeySequence::HelpContents);
  helpMenu_->addSeparator();
  helpMenu_->addAction(tr("&About Tracking Workbench"), this,
                       [this] { QMessageBox::about(this, tr("About Tracking Workbench"), aboutText()); });
}

void MainWindow::buildToolbar() {
  auto* tools = addToolBar(tr("Robot"));
  tools->setObjectName(QStringLiteral("toolbar_robot"));
  tools->addWidget(new QLabel(tr(" Robot: ")));
  robotSelector_ = new QComboBox;
  robotSelector_->setObjectName(QStringLiteral("robotSelector"));
  robotSelector_->setToolTip(tr("Shipped robots (resources/robots) and files you opened"));
  robotSelector_->setMinimumContentsLength(18);
  tools->addWidget(robotSelector_);
  refreshRobotSelector();
  connect(robotSelector_, qOverload<int>(&QComboBox::activated), this, [this](int index) {
    if (!requestRobot(robotSelector_->itemData(index).toString())) refreshRobotSelector();
  });
  tools->addSeparator();
  estop_ = tools->addAction(tr("E-STOP"));
  estop_->setObjectName(QStringLiteral("action_estop"));
  estop_->setToolTip(tr("Stop commanding motion now (Esc, wherever the focus is)"));
  connect(estop_, &QAction::triggered, this, [this] { eStopNow(tr("E-STOP")); });
  if (auto* b = tools->widgetForAction(estop_)) {
    b->setObjectName(QStringLiteral("toolbarEStop"));
    b->setMinimumWidth(110);
    b->setStyleSheet(QStringLiteral("background: #c62828; color: white; font-weight: bold; padding: 4px 14px; font-size: 14px"));
  }
  stopState_ = new QToolButton;
  stopState_->setObjectName(QStringLiteral("stopState"));
  stopState_->setStyleSheet(
      QStringLiteral("QToolButton { background: #ffb300; color: black; font-weight: bold; padding: 4px 12px; }"));
  connect(stopState_, &QToolButton::clicked, this,
          [this] { engine_->post(engine::EngineCommand::simple(engine::EngineCommand::Type::ResetStop)); });
  stopStateAction_ = tools->addWidget(stopState_);
  stopStateAction_->setVisible(false);
  stopLabel_ = new QLabel;
  stopLabel_->setObjectName(QStringLiteral("stopStatus"));
  stopLabel_->setStyleSheet(QStringLiteral("color: white; background: #c62828; font-weight: bold; padding: 1px 8px"));
  stopLabel_->hide();
  statusBar()->addPermanentWidget(stopLabel_);
  poseLabel_ = new QLabel;
  poseLabel_->setObjectName(QStringLiteral("poseLabel"));
  statusBar()->addPermanentWidget(poseLabel_);

  stopGuard_ = new widgets::StopGuard(this);
  stopGuard_->addStopButton(toolbarEStop());
  stopGuard_->addStopButton(jogPanel_->eStopButton());
  connect(stopGuard_, &widgets::StopGuard::stopRequested, this, &MainWindow::eStopNow);
}

QWidget* MainWindow::toolbarEStop() const { return findChild<QWidget*>(QStringLiteral("toolbarEStop")); }

void MainWindow::wireEngine() {
  connect(engine_, &coreqt::EngineController::samplesArrived, jitterPanel_, &widgets::JitterPanel::addSamples);
  connect(engine_, &coreqt::EngineController::statusChanged, jogPanel_, &widgets::JogPanel::setStatus);
  connect(engine_, &coreqt::EngineController::statusChanged, this, &MainWindow::showEngineStatus);
  connect(engine_, &coreqt::EngineController::samplesArrived, servoPanel_, &widgets::ServoMonitorPanel::addSamples);
  connect(engine_, &coreqt::EngineController::samplesArrived, ioPanel_, &widgets::IoPanel::addSamples);
  connect(engine_, &coreqt::EngineController::samplesArrived, encoderPanel_, &widgets::EncoderPanel::addSamples);
  connect(engine_, &coreqt::EngineController::connectionChanged, ioPanel_, &widgets::IoPanel::setConnected);
  connect(engine_, &coreqt::EngineController::connectionChanged, this, [this](bool on) {
    jointPanel_->setLive(on);
    if (!on) {
      showStopped(QString(), false);
      return;
    }
    // A new link starts from the panels' choices.
    servoPanel_->clear();
    engine_->post(engine::EngineCommand::setMonitor(servoPanel_->monitorTypes()));
    engine_->post(engine::EngineCommand::ioWindow(static_cast<std::uint16_t>(ioPanel_->window())));
  });
  connect(servoPanel_, &widgets::ServoMonitorPanel::monitorTypesChanged, this,
          [this](const link::MonitorTypes& t) { engine_->post(engine::EngineCommand::setMonitor(t)); });
  connect(ioPanel_, &widgets::IoPanel::windowChanged, this,
          [this](int top) { engine_->post(engine::EngineCommand::ioWindow(static_cast<std::uint16_t>(top))); });
  connect(ioPanel_, &widgets::IoPanel::writeRequested, this, [this](const link::IoWrite& w) {
    if (!engine_->post(engine::EngineCommand::writeOutputs(w)))
      statusBar()->showMessage(tr("I/O write not sent: not connected"), 5000);
  });
  for (const auto& dir : util::resourceSearchPath("WB_IO_PATH", "io")) {
    QString err;
    if (ioPanel_->loadNames(QString::fromStdString(dir + "/melfa-sim.json"), err)) break;
  }
}

void MainWindow::wirePanels() {
  connect(jogPanel_, &widgets::JogPanel::connectRequested, this,
          [this](const QString& spec, double period) { connectEngine(spec, period); });
  connect(jogPanel_, &widgets::JogPanel::disconnectRequested, this, &MainWindow::disconnectEngine);
  connect(jogPanel_, &widgets::JogPanel::jogJoint, this,
          [this](int axis, double v) { engine_->post(engine::EngineCommand::jogJoint(axis, v)); });
  connect(jogPanel_, &widgets::JogPanel::jogCartesian, this, [this](const QVector<double>& tw, bool tool) {
    std::array<double, 6> twist{};
    for (int i = 0; i < 6 && i < tw.size(); ++i) twist[static_cast<std::size_t>(i)] = tw[i];
    engine_->post(engine::EngineCommand::jogCartesian(twist, tool));
  });
  connect(jogPanel_, &widgets::JogPanel::jogStopped, this,
          [this] { engine_->post(engine::EngineCommand::simple(engine::EngineCommand::Type::JogStop)); });
  connect(jogPanel_, &widgets::JogPanel::moveRequested, this, &MainWindow::moveTo);
  connect(jogPanel_, &widgets::JogPanel::homeRequested, this, [this] {
    if (!robot_) return;
    const Eigen::VectorXd r = robot_->readyPose();
    moveTo(QVector<double>(r.data(), r.data() + r.size()));
  });
  connect(jogPanel_, &widgets::JogPanel::eStop, this, [this] { eStopNow(tr("E-STOP")); });
  connect(jogPanel_, &widgets::JogPanel::resetStop, this,
          [this] { engine_->post(engine::EngineCommand::simple(engine::EngineCommand::Type::ResetStop)); });
  connect(jogPanel_, &widgets::JogPanel::runTrajectoryRequested, this, &MainWindow::runTrajectory);
  connect(programs_, &ProgramBridge::moveRequested, this, &MainWindow::moveTo);
  connect(programs_, &ProgramBridge::message, this, [this](const QString& m) { statusBar()->showMessage(m, 8000); });
  connect(jogPanel_, &widgets::JogPanel::recordToggled, this, &MainWindow::toggleRecording);
  connect(replayPanel_, &widgets::ReplayPanel::replayPose, this, &MainWindow::showReplayPose);
  connect(replayPanel_, &widgets::ReplayPanel::replayEnded, this, &MainWindow::endReplay);
  connect(explorerPanel_, &widgets::ControllerExplorerPanel::runLiveRequested, this, &MainWindow::runNmpcLive);
  connect(identPanel_, &widgets::IdentificationPanel::applyRequested, this, &MainWindow::applyIdentifiedAxis);
  connect(explorerPanel_, &widgets::ControllerExplorerPanel::spheresChanged, armView_, &widgets::ArmView::setObstacles);
  // Work that took a while goes into the autosave copy at once, not at the next minute.
  connect(identPanel_, &widgets::IdentificationPanel::fitFinished, this, [this](bool ok) {
    if (ok) sessions_->autosaveNow();
  });
  connect(explorerPanel_, &widgets::ControllerExplorerPanel::runFinished, this, [this](bool ok) {
    if (ok) sessions_->autosaveNow();
  });

  connect(trajectoryPanel_, &widgets::TrajectoryPanel::studyChanged, this,
          [this](std::shared_ptr<const trajectory::StudyResult> s) {
            splineErrorPanel_->setStudy(s);
            armView_->setTrajectoryOverlay(s);
            updateRunAvailability();
          });
  // Play is a preview: a ghost arm, never the live arm, the joint panel or the status bar.
  ghostTimer_ = new QTimer(this);
  ghostTimer_->setSingleShot(true);
  ghostTimer_->setInterval(2500);
  connect(ghostTimer_, &QTimer::timeout, this, [this] {
    if (!trajectoryPanel_->playing()) armView_->clearGhost();
  });
  connect(trajectoryPanel_, &widgets::TrajectoryPanel::animatedJoints, this, [this](const QVector<double>& q) {
    armView_->setGhost(q);
    ghostTimer_->start();
  });

  armSource_ = new coreqt::ArmStateSource(armState_, 60.0, this);
  // Joint values need not arrive faster than the 3D view draws them (15 Hz on a software
  // renderer): the joint and jog panels repaint at the same rate.
  connect(armView_, &widgets::ArmView::frameRateKnown, this, [this](double hz) {
    armSource_->setRate(hz);
    if (liveSource_) liveSource_->setRate(hz);
  });
  connect(armSource_, &coreqt::ArmStateSource::armStateChanged, this, &MainWindow::showArmState);
  connect(jointPanel_, &widgets::JointPanel::jointsChanged, this, [this](const QVector<double>& q) {
    if (engine_->connected()) moveTo(q);  // the real (or simulated) arm moves there
    else publishJoints(q);
  });
}

void MainWindow::restoreLayout() {
  QSettings settings;
  const QRect saved = settings.value(QStringLiteral("window/rect")).toRect();
  const QScreen* screen = QGuiApplication::primaryScreen();
  const QRect available = screen ? screen->availableGeometry() : QRect(0, 0, 1280, 800);
  intended_ = initialGeometry(available, saved);
  setGeometry(intended_);
  firstLayout_ = !restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
}

QRect MainWindow::initialGeometry(const QRect& available, const QRect& saved) {
  if (saved.isValid() && saved.width() >= 400 && saved.height() >= 300 && saved.width() <= available.width() &&
      saved.height() <= available.height()) {
    QRect r = saved;  // on this screen, wholly: moved in where it hangs over an edge
    if (r.right() > available.right()) r.moveRight(available.right());
    if (r.bottom() > available.bottom()) r.moveBottom(available.bottom());
    if (r.left() < available.left()) r.moveLeft(available.left());
    if (r.top() < available.top()) r.moveTop(available.top());
    return r;
  }
  const QSize size(available.width() * 9 / 10, available.height() * 9 / 10);
  QRect r(QPoint(0, 0), size);
  r.moveCenter(available.center());
  return r;
}

void MainWindow::setInitialSize(const QSize& size) {
  QRect r(QPoint(0, 0), size);
  r.moveCenter(geometry().center());
  intended_ = r;
  setGeometry(r);
}

void MainWindow::saveLayout() {
  QSettings settings;
  settings.setValue(QStringLiteral("window/rect"), isMaximized() || isFullScreen() ? normalGeometry() : geometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
}

void MainWindow::eStopNow(const QString& how) {
  if (!engine_->connected()) {
    statusBar()->showMessage(tr("%1: nothing to stop (not connected)").arg(how), 5000);
    return;
  }
  engine_->eStop();  // the engine's next status (within 20 ms) shows the stop everywhere
  statusBar()->showMessage(tr("%1: motion stopped").arg(how), 8000);
}

void MainWindow::showEngineStatus(const wb::engine::EngineStatus& s) {
  if (s.stop == engine::StopReason::None) {
    if (!stopReason_.isEmpty()) showStopped(QString(), false);
    return;
  }
  const QString reason = QString::fromLatin1(engine::stopReasonText(s.stop));
  if (reason == stopReason_ && stopState_->isEnabled() == !s.linkLost) return;  // 50 Hz: only changes
  showStopped(reason, !s.linkLost);
}

void MainWindow::showStopped(const QString& reason, bool canReset) {
  stopReason_ = reason;
  const bool stopped = !reason.isEmpty();
  stopStateAction_->setVisible(stopped);
  stopState_->setText(canReset ? tr("STOPPED — Reset") : tr("STOPPED"));
  stopState_->setEnabled(canReset);
  stopState_->setToolTip(tr("%1%2").arg(reason, canReset ? tr("\nClick to acknowledge: the arm holds its position and "
                                                              "accepts motion commands again")
                                                         : QString()));
  stopLabel_->setText(tr("STOPPED: %1").arg(reason));
  stopLabel_->setVisible(stopped);
  armView_->setStopBanner(stopped ? tr("STOPPED — %1").arg(reason) : QString());
  if (stopped) {  // a stopped arm plans nothing
    plan_.reset();
    armView_->setPlannedPath({});
  }
  applyMotionLock();
}

void MainWindow::applyMotionLock() {
  const bool connected = engine_->connected();
  const QString why = tr("Stopped (%1): Reset the stop before moving again").arg(stopReason_);
  jointPanel_->setLocked(connected && !stopReason_.isEmpty() ? why : QString());
  explorerPanel_->setLiveAvailable(connected && stopReason_.isEmpty(), connected ? why : QString());
  programs_->setMotionAllowed(connected && stopReason_.isEmpty(),
                              connected ? why : tr("Not connected: Connect in the Jog panel to run programs"));
  updateRunAvailability();
}

void MainWindow::updateRunAvailability() {
  const auto s = trajectoryPanel_->study();
  if (!s) jogPanel_->setTrajectoryAvailable(false, tr("No trajectory: set one up in the Trajectory panel"));
  else if (trajectoryPanel_->hasError())
    jogPanel_->setTrajectoryAvailable(false, tr("The Trajectory panel shows an error: %1").arg(trajectoryPanel_->errorText()));
  else jogPanel_->setTrajectoryAvailable(true);
}

MainWindow::~MainWindow() {
  disconnectEngine();
  vision_->stop();
}

bool MainWindow::applyIdentifiedAxis(int axis, const QString& modelJson) {
  QString error;
  coreqt::EngineController::AxisApplied how = coreqt::EngineController::AxisApplied::Refused;
  try {
    const auto r = ident::axisResponseFromJson(nlohmann::json::parse(modelJson.toStdString()), axis - 1,
                                               tr("identified in the workbench").toStdString());
    how = engine_->applySimAxis(
        r, [this](QString& why) { return connectEngine(QStringLiteral("sim"), kDefaultPeriod, &why); }, error);
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  if (how == coreqt::EngineController::AxisApplied::Refused) {
    statusBar()->showMessage(tr("Model not applied: %1").arg(error), 10000);
    return false;
  }
  statusBar()->showMessage(tr("Simulated axis %1 answers as the identified model%2")
                               .arg(axis)
                               .arg(how == coreqt::EngineController::AxisApplied::Reconnected
                                        ? tr(" (reconnected)")
                                        : tr(" from the next connection of the simulated link")),
                           8000);
  return true;
}

bool MainWindow::startVision() {
  QString error;
  const bool ok = vision_->start({}, error);
  if (ok) qCInfo(coreqt::lcVision).noquote() << "synthetic cameras running";
  else qCWarning(coreqt::lcVision).noquote() << "cameras not running:" << error;
  if (!ok) statusBar()->showMessage(tr("Cameras not running: %1").arg(error), 10000);
  return ok;
}

bool MainWindow::connectEngine(const QString& spec, double period, QString* why) {
  disconnectEngine();
  QString error;
  Eigen::VectorXd start;
  if (robot_ && simStart_.size() == robot_->dof())
    start = Eigen::Map<const Eigen::VectorXd>(simStart_.constData(), simStart_.size());
  if (!robot_ || !engine_->connectLink(spec, robot_, period, error, start)) {
    jogPanel_->setError(error);
    statusBar()->showMessage(tr("Not connected: %1").arg(error), 10000);
    if (why) *why = error;
    return false;
  }
  liveSource_ = new coreqt::ArmStateSource(*engine_->armState(), 1000.0 / armView_->minFrameMs(), this);
  connect(liveSource_, &coreqt::ArmStateSource::armStateChanged, this, &MainWindow::showLiveState);
  programs_->setArmSource(liveSource_);
  jogPanel_->setConnected(true, engine_->linkName());
  showStopped(QString(), false);
  jitterPanel_->clear();
  liveSource_->refresh();
  statusBar()->showMessage(tr("Engine running on %1").arg(engine_->linkName()), 5000);
  return true;
}

void MainWindow::disconnectEngine() {
  if (!engine_ || !engine_->connected()) return;
  programs_->setArmSource(nullptr);
  plan_.reset();  // no engine, no plan
  armView_->setPlannedPath({});
  delete liveSource_;
  liveSource_ = nullptr;
  engine_->disconnectLink();
  jogPanel_->setConnected(false, QString());
  showStopped(QString(), false);
  publishJoints(jointPanel_->jointValues());
}

void MainWindow::showLiveState(const QVector<double>& q) {
  jogPanel_->setJointValues(q);
  if (!jointPanel_->isEditing()) jointPanel_->setJointValues(q);
  showArmState(q);
  showPlannedPath();
}

void MainWindow::showPlannedPath() {
  if (!plan_) return;
  // Only while the MPC drives the arm: a stop or another motion clears it.
  if (!stopReason_.isEmpty() || QString::fromLatin1(engine_->lastStatus().controller) != QLatin1String("nmpc-ddp")) {
    if (armView_->plannedPathShown() || !stopReason_.isEmpty()) {
      plan_.reset();
      armView_->setPlannedPath({});
    }
    return;
  }
  nmpc::PlannedPath p;
  if (!plan_->read(p)) return;
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < p.count; ++k) pts.emplace_back(p.points[k][0], p.points[k][1], p.points[k][2]);
  armView_->setPlannedPath(pts);
}

void MainWindow::moveTo(const QVector<double>& target) {
  if (!robot_ || !engine_->connected() || !stopReason_.isEmpty()) return;
  try {
    const Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(target.constData(), target.size());
    engine_->post(engine::EngineCommand::run(std::make_shared<engine::MoveTo>(*robot_, t, jogPanel_->speedFraction())));
  } catch (const std::exception& e) {
    jogPanel_->setError(QString::fromStdString(e.what()));
  }
}

void MainWindow::runTrajectory() {
  if (!robot_ || !engine_->connected()) return;
  auto refuse = [this](const QString& why) {
    jogPanel_->setError(tr("Run trajectory refused: %1").arg(why));
    statusBar()->showMessage(tr("Run trajectory refused: %1").arg(why), 10000);
  };
  if (!stopReason_.isEmpty()) return refuse(tr("the engine is stopped (%1)").arg(stopReason_));
  if (trajectoryPanel_->hasError())
    return refuse(
        tr("the Trajectory panel shows an error (%1); the path drawn is the last valid one").arg(trajectoryPanel_->errorText()));
  const auto traj = trajectoryPanel_->currentTrajectory();
  if (!traj) return refuse(tr("no trajectory for the chosen method"));
  if (traj->dof() != robot_->dof()) return refuse(tr("the trajectory was computed for another robot"));
  try {
    engine_->post(engine::EngineCommand::run(engine::trajectoryRun(*robot_, traj)));
    statusBar()->showMessage(tr("Running the %1 trajectory (%2 s) after a move to its start")
                                 .arg(trajectoryPanel_->currentMethodName())
                                 .arg(traj->endTime() - traj->startTime(), 0, 'f', 2),
                             5000);
  } catch (const std::exception& e) {
    jogPanel_->setError(QString::fromStdString(e.what()));
  }
}

void MainWindow::runNmpcLive(const QString& solver, const QString& horizon, const QVector<QVector4D>& spheres) {
  if (!robot_ || !engine_->connected() || !stopReason_.isEmpty()) return;
  try {
    const QVector<double> now = jogPanel_->jointValues();
    nmpc::LiveNmpcRequest req;
    req.solver = solver.toStdString();
    req.horizon = horizon.toStdString();
    req.feed = vision_->feed();  // the cameras' obstacles, when they run
    if (solver == QLatin1String("ddp")) req.plan = std::make_shared<nmpc::PlannedPathFeed>();
    for (const auto& s : spheres) req.spheres.push_back({Eigen::Vector3d(s.x(), s.y(), s.z()), s.w()});
    const nmpc::LiveNmpc live = nmpc::makeLiveNmpc(robot_, Eigen::Map<const Eigen::VectorXd>(now.constData(), now.size()), req);
    engine_->post(engine::EngineCommand::run(live.motion));
    plan_ = req.plan;
    statusBar()->showMessage(tr("NMPC (%1, horizon %2) running a %3 s sweep on the engine%4")
                                 .arg(solver, horizon)
                                 .arg(live.duration, 0, 'f', 2)
                                 .arg(req.feed ? tr(", avoiding what the cameras see") : QString()),
                             5000);
  } catch (const std::exception& e) {
    jogPanel_->setError(QString::fromStdString(e.what()));
  }
}

void MainWindow::toggleRecording(bool on) {
  if (!on) {
    engine_->stopRecording();
    statusBar()->showMessage(tr("Recording stopped"), 5000);
    return;
  }
  const QString path = widgets::saveFileName(
      this, QStringLiteral("recording"), tr("Record to"),
      QStringLiteral("run-%1.csv").arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))),
      tr("CSV (*.csv)"));
  QString error;
  if (path.isEmpty() || !engine_->startRecording(path, error)) {
    if (!path.isEmpty()) jogPanel_->setError(error);
    jogPanel_->setRecording(false);
    return;
  }
  statusBar()->showMessage(tr("Recording to %1 (and %1.json)").arg(path), 5000);
}

bool MainWindow::loadRobot(const QString& nameOrPath, bool quiet, QString* why) {
  std::shared_ptr<const model::RobotModel> arm;
  try {
    auto m = std::make_shared<model::RobotModel>(model::loadRobot(nameOrPath.toStdString()));
    if (m->dof() > model::kMaxJoints)
      throw model::ModelError(m->filePath, "/joints",
                              "the workbench drives at most " + std::to_string(model::kMaxJoints) + " joints");
    arm = std::move(m);
  } catch (const std::exception& e) {
    if (!quiet)
      QMessageBox::critical(this, tr("Cannot load robot"),
                            tr("The robot was not loaded; %1 stays active.\n\n%2")
                                .arg(robot_ ? QString::fromStdString(robot_->displayName) : tr("no robot"),
                                     QString::fromStdString(e.what())));
    statusBar()->showMessage(tr("Robot not loaded: %1").arg(QString::fromStdString(e.what())), 10000);
    if (why) *why = QString::fromStdString(e.what());
    return false;
  }
  // A file is kept by its absolute path, so the panels and the next start find it from anywhere.
  model::RobotSpec parsed = model::parseRobotSpec(nameOrPath.toStdString());
  const QString file = QString::fromStdString(parsed.nameOrPath);
  const bool fromFile = file.contains(QLatin1Char('/')) || file.endsWith(QLatin1String(".json")) || model::isUrdfPath(parsed.nameOrPath);
  QString spec = nameOrPath;
  if (fromFile) {  // in one form (key order, numbers), so that the same robot is known as the same
    parsed.nameOrPath = QFileInfo(file).absoluteFilePath().toStdString();
    spec = QString::fromStdString(model::robotSpecString(parsed));
  }
  arm_ = arm;
  engine_->setSimAxes({});  // identified axes belong to the robot they were identified on
  QString toolNote;
  tool_ = savedToolFor(*arm, spec, &toolNote);
  installRobot(std::make_shared<model::RobotModel>(model::withTool(*arm, tool_)));
  robotRef_ = fromFile ? session::RobotRef{{}, spec.toStdString()} : session::RobotRef{spec.toStdString(), {}};
  identPanel_->setRobot(spec, robot_->dof());
  QSettings().setValue(QStringLiteral("robot/last"), spec);
  refreshRobotSelector();
  updateTitle();
  qCInfo(coreqt::lcUi).noquote() << "robot" << QString::fromStdString(robot_->name) << "from"
                                 << QString::fromStdString(robot_->filePath);
  QString notes = toolNote.isEmpty() ? QString() : QStringLiteral("; ") + toolNote;
  for (const auto& n : robot_->importNotes) notes += QStringLiteral("; ") + QString::fromStdString(n);
  statusBar()->showMessage(tr("Loaded %1 (%2 joints) from %3%4")
                               .arg(QString::fromStdString(robot_->displayName))
                               .arg(robot_->dof())
                               .arg(QString::fromStdString(robot_->filePath), notes),
                           notes.isEmpty() ? 5000 : 15000);
  return true;
}

void MainWindow::installRobot(std::shared_ptr<const model::RobotModel> m) {
  const bool wasSim = engine_->connected() && engine_->linkName().startsWith(QLatin1String("sim"));
  if (engine_->connected()) disconnectEngine();  // the engine runs one robot model
  robot_ = std::move(m);
  reconnectSim_ = wasSim;
  simStart_.clear();
  endReplay();  // a recording is shown on the robot it was loaded for
  armView_->setRobot(*robot_);
  vision_->setRobot(*robot_);
  jointPanel_->setRobot(*robot_);
  jogPanel_->setRobot(*robot_);
  programs_->setRobot(robot_);
  trajectoryPanel_->setRobot(*robot_);
  explorerPanel_->setRobot(QString::fromStdString(robot_->name));  // when it is a built-in one
  servoPanel_->setAxisCount(robot_->dof());
  encoderPanel_->setRobot(*robot_);
  publishJoints(jointPanel_->jointValues());
  armSource_->refresh();  // show the new robot at once, not at the next tick
  if (reconnectSim_) connectEngine(QStringLiteral("sim"));
  reconnectSim_ = false;
}

void MainWindow::refreshRobotSelector() {
  const QSignalBlocker block(robotSelector_);
  robotSelector_->clear();
  for (const auto& name : model::listRobots())
    robotSelector_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  if (!robot_) return;
  const QString current = QString::fromStdString(robot_->name);
  int idx = robotSelector_->findData(current);
  const bool shipped = idx >= 0 && QFileInfo(QString::fromStdString(robot_->filePath)).completeBaseName() == current;
  if (!shipped) {
    robotSelector_->addItem(tr("%1 (file)").arg(current), QString::fromStdString(robot_->filePath));
    idx = robotSelector_->count() - 1;
  }
  robotSelector_->setCurrentIndex(idx);
}

void MainWindow::openRobotFile() {
  const QString path = widgets::openFileName(this, QStringLiteral("robot"), tr("Open robot file"),
                                             tr("Robot descriptions (*.json *.urdf);;All files (*)"));
  if (path.isEmpty()) return;
  if (!path.endsWith(QLatin1String(".urdf"), Qt::CaseInsensitive)) {
    requestRobot(path);
    return;
  }
  // A URDF: which chain of its tree is the arm (the current choice when it is this file).
  model::UrdfChoice initial;
  const model::RobotSpec current = model::parseRobotSpec(robotRef_.file);
  if (QFileInfo(QString::fromStdString(current.nameOrPath)) == QFileInfo(path)) initial = current.choice;
  widgets::UrdfChainDialog dialog(path, initial, this);
  if (!dialog.fileError().isEmpty()) {
    QMessageBox::critical(this, tr("Cannot load robot"),
                          tr("The robot was not loaded; %1 stays active.\n\n%2")
                              .arg(robot_ ? QString::fromStdString(robot_->displayName) : tr("no robot"), dialog.fileError()));
    return;
  }
  if (dialog.exec() == QDialog::Accepted) requestRobot(dialog.spec());
}

bool MainWindow::confirmArmRestart(const QString& title, const QString& change) {
  if (!engine_->connected()) return true;
  const bool sim = engine_->linkName().startsWith(QLatin1String("sim"));
  QString text = engine_->moving() ? tr("The arm is moving. %1 stops it first.\n\n").arg(change) : QString();
  text += sim ? tr("The simulated arm is reconnected and starts again in its ready pose (the arm is re-homed).")
              : tr("The engine disconnects from %1; connect again afterwards.").arg(engine_->linkName());
  if (QMessageBox::question(this, title, text, QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel) != QMessageBox::Yes)
    return false;
  if (engine_->moving()) engine_->eStop();  // (the status says "stopped" only at the next poll)
  return true;
}

bool MainWindow::requestRobot(const QString& nameOrPath) {
  if (!confirmArmRestart(tr("Switch the robot?"), tr("Switching the robot"))) return false;
  return loadRobot(nameOrPath);
}

void MainWindow::publishJoints(const QVector<double>& q) {
  engine::ArmState s;
  s.sequence = ++sequence_;
  s.dof = std::min<int>(q.size(), model::kMaxJoints);
  for (int i = 0; i < s.dof; ++i) s.q[i] = q[i];
  armState_.publish(s);
}

void MainWindow::showArmState(const QVector<double>& q) {
  if (!robot_ || q.size() != robot_->dof()) return;
  // Any motion of the arm (commanded here, by the pendant, coasting after a stop) ends a
  // replay: while the arm moves the 3D view shows the arm.
  bool moved = false;  // (a first pose, or another robot's, is not motion)
  for (int i = 0; !moved && liveQ_.size() == q.size() && i < q.size(); ++i) moved = std::abs(q[i] - liveQ_[i]) > 1e-4;
  if (moved || (engine_->connected() && engine_->moving())) liveMoved_.start();
  liveQ_ = q;
  if (replaying_ && liveMoved_.isValid() && liveMoved_.elapsed() < 1000) endReplay();
  if (!replaying_) armView_->setJointValues(q);
  vision_->setPose(q);
  programPanel_->setLiveJoints(q);
  programs_->setArmJoints(q);
  const Eigen::VectorXd qe = Eigen::Map<const Eigen::VectorXd>(q.constData(), q.size());
  poseLabel_->setText(widgets::poseText(kinematics::toolPose(*robot_, qe)));
}

void MainWindow::showReplayPose(const QVector<double>& measured, const QVector<double>& commanded, const QString& banner) {
  if (!robot_) return;
  if (measured.size() != robot_->dof()) {
    statusBar()->showMessage(tr("The recording has %1 joints, %2 has %3: not shown in the 3D view")
                                 .arg(measured.size())
                                 .arg(QString::fromStdString(robot_->displayName))
                                 .arg(robot_->dof()),
                             8000);
    return;
  }
  const std::string recorded = replayPanel_->recording() ? replayPanel_->recording()->info.robot : std::string();
  if (!recorded.empty() && recorded != robot_->name) {
    statusBar()->showMessage(tr("The recording is of %1, the robot loaded is %2: not shown in the 3D view")
                                 .arg(QString::fromStdString(recorded), QString::fromStdString(robot_->name)),
                             8000);
    return;
  }
  if ((engine_->connected() && engine_->moving()) || (liveMoved_.isValid() && liveMoved_.elapsed() < 1000)) {
    statusBar()->showMessage(tr("The arm is moving: the 3D view shows the arm, not the recording"), 5000);
    return;
  }
  replaying_ = true;
  armView_->setReplayBanner(banner);
  armView_->setJointValues(measured);
  armView_->setGhost(commanded);
}

void MainWindow::endReplay() {
  if (!replaying_) return;
  replaying_ = false;
  replayPanel_->setPlaying(false);  // a playing cursor would take the view back at its next step
  armView_->setReplayBanner(QString());
  armView_->clearGhost();
  if (robot_ && liveQ_.size() == robot_->dof()) armView_->setJointValues(liveQ_);
}

void MainWindow::raisePanel(const QString& name) {
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("dock_") + name)) {
    dock->show();
    dock->raise();
    // The replay's plots need height: the bottom docks take half the window when it comes up.
    if (name == QLatin1String("replay")) {
      if (!isVisible()) replayRoom_ = true;  // once shown (showEvent), after the first layout
      else if (dock->height() < height() / 2) resizeDocks({dock}, {height() / 2}, Qt::Vertical);
    }
  }
}

QString MainWindow::poseText() const { return poseLabel_->text(); }

void MainWindow::showEvent(QShowEvent* e) {
  QMainWindow::showEvent(e);
  if (intended_.isNull()) return;
  const QRect want = intended_;
  intended_ = QRect();
  const bool first = firstLayout_;
  firstLayout_ = false;
  // Once mapped: the size asked for before show may have been stretched by layouts not yet
  // settled; and on the first start the 3D view gets most of the room.
  QTimer::singleShot(0, this, [this, want, first] {
    if (!isMaximized() && !isFullScreen() && size() != want.size()) resize(want.size());
    if (first) {
      auto* bottom = findChild<QDockWidget*>(QStringLiteral("dock_spline_errors"));
      auto* left = findChild<QDockWidget*>(QStringLiteral("dock_joints"));
      if (bottom) resizeDocks({bottom}, {std::max(220, height() / 3)}, Qt::Vertical);
      if (left) resizeDocks({left}, {std::clamp(width() / 4, 400, 520)}, Qt::Horizontal);
    }
    if (replayRoom_) {
      replayRoom_ = false;
      if (auto* replay = findChild<QDockWidget*>(QStringLiteral("dock_replay"))) resizeDocks({replay}, {height() / 2}, Qt::Vertical);
    }
  });
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!sessions_->maybeKeep(tr("quitting"))) {
    e->ignore();
    return;
  }
  if (engine_->moving()) {
    const auto answer = QMessageBox::question(this, tr("Quit while the arm moves?"),
                                              tr("The engine is commanding motion. Quitting stops the arm first."),
                                              QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel);
    if (answer != QMessageBox::Yes) {
      e->ignore();
      return;
    }
    engine_->eStop();
  }
  saveLayout();
  sessions_->endCleanly();
  QMainWindow::closeEvent(e);
}

QString MainWindow::shortcutsText() {
  return tr(
      "Esc\tE-STOP: stop commanding motion, wherever the focus is (also in dialogs and menus)\n"
      "Ctrl+O\tOpen a robot file (JSON or URDF)\n"
      "Ctrl+N\tNew session\n"
      "Ctrl+Shift+O\tOpen a session\n"
      "Ctrl+S\tSave the session (Ctrl+Shift+S: save it as)\n"
      "Ctrl+Q\tQuit (asks first while the arm moves or changes are not saved)\n"
      "F1\tThis list\n\n"
      "3D view: left drag orbits, middle drag pans, right drag or the wheel zooms.\n"
      "Joint sliders on a connected arm: drag the handle and let go to move; a spin box moves "
      "on Enter or when you leave it. Clicks on the groove, arrow keys and the wheel do not move the arm.");
}

QString MainWindow::aboutText() {
  return tr("<h3>Tracking Workbench %1</h3>"
            "<p>High-accuracy trajectory tracking for industrial arms: the Mitsubishi MELFA RV-2F, the Stanford arm, "
            "the IRp-6 and the Puma 560.</p>"
            "<p>After W. Zwonarz's doctoral thesis at AGH University of Science and Technology, Kraków, on "
            "high-accuracy trajectory tracking of industrial manipulators.</p>"
            "<p>Licence: Apache-2.0.</p>"
            "<p>Built with Qt %2 (running %3), VTK %4, Qwt %5, OpenCV %6, Eigen %7.%8.%9.</p>")
      .arg(QStringLiteral(WB_VERSION), QStringLiteral(QT_VERSION_STR), QString::fromLatin1(qVersion()),
           QString::fromLatin1(vtkVersion::GetVTKVersion()), QStringLiteral(QWT_VERSION_STR), QStringLiteral(CV_VERSION))
      .arg(EIGEN_WORLD_VERSION)
      .arg(EIGEN_MAJOR_VERSION)
      .arg(EIGEN_MINOR_VERSION);
}

QString MainWindow::manualPath() {
  QStringList candidates;
  const QByteArray doc = qgetenv("WB_DOC_DIR");
  if (!doc.isEmpty()) candidates << QString::fromLocal8Bit(doc) + QStringLiteral("/README.md");
  const QString bin = QCoreApplication::applicationDirPath();
  candidates << bin + QStringLiteral("/../share/doc/tracking-workbench/README.md");
  for (const auto& dir : util::resourceSearchPath("WB_ROBOT_PATH", "robots"))
    candidates << QString::fromStdString(dir) + QStringLiteral("/../../README.md");
  for (const QString& c : candidates)
    if (QFileInfo(c).isFile()) return QFileInfo(c).canonicalFilePath();
  return QString();
}

}  // namespace wb::app
