#include "MainWindow.hpp"

#include <QAction>
#include <QDateTime>
#include <QShortcut>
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
#include "CameraPanel.hpp"
#include "IdentificationPanel.hpp"
#include "ident/PolyModel.hpp"
#include <nlohmann/json.hpp>
#include "ControllerExplorerPanel.hpp"
#include "VisionBridge.hpp"
#include "control/ControllerComparison.hpp"
#include "nmpc/NmpcController.hpp"
#include "trajectory/JointMove.hpp"
#include "JitterPanel.hpp"
#include "JogPanel.hpp"
#include "engine/FollowTrajectory.hpp"
#include "engine/MoveTo.hpp"
#include "engine/Sequence.hpp"
#include "ArmView.hpp"
#include "JointPanel.hpp"
#include "PoseText.hpp"
#include "SplineErrorPanel.hpp"
#include "TrajectoryPanel.hpp"
#include "ServoMonitorPanel.hpp"
#include "IoPanel.hpp"
#include "EncoderPanel.hpp"
#include "util/SearchPath.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "model/ModelError.hpp"
#include "model/RobotLoader.hpp"

namespace wb::app {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("Tracking Workbench"));
  armView_ = new widgets::ArmView(this);
  setCentralWidget(armView_);

  // A dock per panel; object names keep QSettings' saved layout stable.
  auto dock = [this](QWidget* panel, const QString& title, const char* name, Qt::DockWidgetArea area, bool scrolled) {
    QWidget* content = panel;
    if (scrolled) {
      auto* scroll = new QScrollArea;
      scroll->setWidget(panel);
      scroll->setWidgetResizable(true);
      content = scroll;
    }
    auto* d = new QDockWidget(title, this);
    d->setObjectName(QString::fromLatin1(name));
    d->setWidget(content);
    addDockWidget(area, d);
    return d;
  };
  jointPanel_ = new widgets::JointPanel;
  trajectoryPanel_ = new widgets::TrajectoryPanel;
  splineErrorPanel_ = new widgets::SplineErrorPanel;
  auto* jointDock = dock(jointPanel_, tr("Joints"), "dock_joints", Qt::LeftDockWidgetArea, true);
  auto* trajDock = dock(trajectoryPanel_, tr("Trajectory"), "dock_trajectory", Qt::LeftDockWidgetArea, true);
  auto* errDock = dock(splineErrorPanel_, tr("Spline errors"), "dock_spline_errors", Qt::BottomDockWidgetArea, false);
  jogPanel_ = new widgets::JogPanel;
  jitterPanel_ = new widgets::JitterPanel;
  auto* jogDock = dock(jogPanel_, tr("Jog"), "dock_jog", Qt::LeftDockWidgetArea, true);
  auto* jitterDock = dock(jitterPanel_, tr("Jitter"), "dock_jitter", Qt::BottomDockWidgetArea, false);
  explorerPanel_ = new widgets::ControllerExplorerPanel;
  auto* explorerDock = dock(explorerPanel_, tr("Controllers"), "dock_controllers", Qt::BottomDockWidgetArea, false);
  cameraPanel_ = new widgets::CameraPanel;
  auto* cameraDock = dock(cameraPanel_, tr("Cameras"), "dock_cameras", Qt::BottomDockWidgetArea, false);
  identPanel_ = new widgets::IdentificationPanel;
  auto* identDock = dock(identPanel_, tr("Identification"), "dock_identification", Qt::BottomDockWidgetArea, false);
  servoPanel_ = new widgets::ServoMonitorPanel;
  auto* servoDock = dock(servoPanel_, tr("Servo monitor"), "dock_servo", Qt::BottomDockWidgetArea, false);
  ioPanel_ = new widgets::IoPanel;
  auto* ioDock = dock(ioPanel_, tr("I/O"), "dock_io", Qt::BottomDockWidgetArea, false);
  encoderPanel_ = new widgets::EncoderPanel;
  auto* encoderDock = dock(encoderPanel_, tr("Encoders"), "dock_encoders", Qt::BottomDockWidgetArea, false);
  tabifyDockWidget(jointDock, trajDock);
  tabifyDockWidget(trajDock, jogDock);
  tabifyDockWidget(errDock, jitterDock);
  tabifyDockWidget(jitterDock, explorerDock);
  tabifyDockWidget(explorerDock, cameraDock);
  tabifyDockWidget(cameraDock, identDock);
  tabifyDockWidget(identDock, servoDock);
  tabifyDockWidget(servoDock, ioDock);
  tabifyDockWidget(ioDock, encoderDock);
  jointDock->raise();
  errDock->raise();

  vision_ = new VisionBridge(cameraPanel_, armView_, this);
  engine_ = new coreqt::EngineController(this);
  connect(engine_, &coreqt::EngineController::samplesArrived, jitterPanel_, &widgets::JitterPanel::addSamples);
  connect(engine_, &coreqt::EngineController::statusChanged, jogPanel_, &widgets::JogPanel::setStatus);
  connect(engine_, &coreqt::EngineController::samplesArrived, servoPanel_, &widgets::ServoMonitorPanel::addSamples);
  connect(engine_, &coreqt::EngineController::samplesArrived, ioPanel_, &widgets::IoPanel::addSamples);
  connect(engine_, &coreqt::EngineController::samplesArrived, encoderPanel_, &widgets::EncoderPanel::addSamples);
  connect(engine_, &coreqt::EngineController::connectionChanged, ioPanel_, &widgets::IoPanel::setConnected);
  connect(engine_, &coreqt::EngineController::connectionChanged, this, [this](bool on) {
    if (!on) return;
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
    if (!engine_->post(engine::EngineCommand::writeOutputs(w))) statusBar()->showMessage(tr("I/O write not sent: not connected"), 5000);
  });
  for (const auto& dir : util::resourceSearchPath("WB_IO_PATH", "io")) {
    QString err;
    if (ioPanel_->loadNames(QString::fromStdString(dir + "/melfa-sim.json"), err)) break;
  }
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
  connect(jogPanel_, &widgets::JogPanel::eStop, this,
          [this] { engine_->post(engine::EngineCommand::simple(engine::EngineCommand::Type::EStop)); });
  connect(jogPanel_, &widgets::JogPanel::resetStop, this,
          [this] { engine_->post(engine::EngineCommand::simple(engine::EngineCommand::Type::ResetStop)); });
  connect(jogPanel_, &widgets::JogPanel::runTrajectoryRequested, this, &MainWindow::runTrajectory);
  connect(explorerPanel_, &widgets::ControllerExplorerPanel::runLiveRequested, this, &MainWindow::runNmpcLive);
  connect(identPanel_, &widgets::IdentificationPanel::applyRequested, this, &MainWindow::applyIdentifiedAxis);
  connect(explorerPanel_, &widgets::ControllerExplorerPanel::spheresChanged, armView_, &widgets::ArmView::setObstacles);
  connect(jogPanel_, &widgets::JogPanel::recordToggled, this, &MainWindow::toggleRecording);
  // Esc is the E-stop wherever the focus is.
  auto* esc = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  esc->setContext(Qt::ApplicationShortcut);
  connect(esc, &QShortcut::activated, jogPanel_, &widgets::JogPanel::eStop);

  connect(trajectoryPanel_, &widgets::TrajectoryPanel::studyChanged, this,
          [this](std::shared_ptr<const trajectory::StudyResult> s) {
            splineErrorPanel_->setStudy(s);
            armView_->setTrajectoryOverlay(s);
            jogPanel_->setTrajectoryAvailable(s != nullptr);
          });
  connect(trajectoryPanel_, &widgets::TrajectoryPanel::animatedJoints, this, [this](const QVector<double>& q) {
    if (engine_->connected()) {
      // A preview: the 3D view shows it for a moment, then the live arm again.
      previewUntilMs_ = QDateTime::currentMSecsSinceEpoch() + 500;
      showArmState(q);
      return;
    }
    jointPanel_->setJointValues(q);
    publishJoints(q);
  });

  auto* fileMenu = menuBar()->addMenu(tr("&File"));
  QAction* open = fileMenu->addAction(tr("&Open robot file..."), this, &MainWindow::openRobotFile);
  open->setShortcut(QKeySequence::Open);
  fileMenu->addSeparator();
  QAction* quit = fileMenu->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
  auto* viewMenu = menuBar()->addMenu(tr("&View"));
  viewMenu->addAction(jointDock->toggleViewAction());
  viewMenu->addAction(trajDock->toggleViewAction());
  viewMenu->addAction(errDock->toggleViewAction());
  viewMenu->addAction(jogDock->toggleViewAction());
  viewMenu->addAction(jitterDock->toggleViewAction());
  viewMenu->addAction(explorerDock->toggleViewAction());
  viewMenu->addAction(cameraDock->toggleViewAction());
  viewMenu->addAction(identDock->toggleViewAction());
  viewMenu->addAction(tr("&Reset 3D view"), armView_, &widgets::ArmView::resetView);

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
    if (!loadRobot(robotSelector_->itemData(index).toString())) refreshRobotSelector();
  });
  tools->addSeparator();
  QAction* estop = tools->addAction(tr("E-STOP"));
  estop->setObjectName(QStringLiteral("action_estop"));
  estop->setToolTip(tr("Stop commanding motion now (Esc)"));
  connect(estop, &QAction::triggered, jogPanel_, &widgets::JogPanel::eStop);
  if (auto* b = tools->widgetForAction(estop))
    b->setStyleSheet(QStringLiteral("background: #c62828; color: white; font-weight: bold; padding: 3px 10px"));

  poseLabel_ = new QLabel;
  poseLabel_->setObjectName(QStringLiteral("poseLabel"));
  statusBar()->addPermanentWidget(poseLabel_);

  armSource_ = new coreqt::ArmStateSource(armState_, 60.0, this);
  connect(armSource_, &coreqt::ArmStateSource::armStateChanged, this, &MainWindow::showArmState);
  connect(jointPanel_, &widgets::JointPanel::jointsChanged, this, [this](const QVector<double>& q) {
    if (engine_->connected()) moveTo(q);  // the real (or simulated) arm moves there
    else publishJoints(q);
  });

  QSettings settings;
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  if (!settings.contains(QStringLiteral("window/geometry"))) resize(1400, 900);
  firstLayout_ = !settings.contains(QStringLiteral("window/state"));
}

MainWindow::~MainWindow() {
  disconnectEngine();
  vision_->stop();
}

bool MainWindow::applyIdentifiedAxis(int axis, const QString& modelJson) {
  try {
    const auto r = ident::toAxisResponse(ident::polyModelFromJson(nlohmann::json::parse(modelJson.toStdString())), axis - 1,
                                         tr("identified in the workbench").toStdString());
    std::vector<link::AxisResponse> axes;
    for (const auto& a : engine_->simAxes())
      if (a.axis != r.axis) axes.push_back(a);
    axes.push_back(r);
    const auto before = engine_->simAxes();
    engine_->setSimAxes(axes);
    const bool wasSim = engine_->connected() && engine_->linkName().startsWith(QLatin1String("sim"));
    if (wasSim && !connectEngine(QStringLiteral("sim"))) {
      engine_->setSimAxes(before);  // the model does not fit this link: keep what ran
      connectEngine(QStringLiteral("sim"));
      return false;
    }
    statusBar()->showMessage(tr("Simulated axis %1 answers as the identified model%2")
                                 .arg(axis)
                                 .arg(wasSim ? tr(" (reconnected)") : tr(" from the next connection of the simulated link")),
                             8000);
    return true;
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Model not applied: %1").arg(QString::fromStdString(e.what())), 10000);
    return false;
  }
}

bool MainWindow::startVision() {
  QString error;
  const bool ok = vision_->start({}, error);
  if (!ok) statusBar()->showMessage(tr("Cameras not running: %1").arg(error), 10000);
  return ok;
}

bool MainWindow::connectEngine(const QString& spec, double period) {
  disconnectEngine();
  QString error;
  Eigen::VectorXd start;
  if (robot_ && simStart_.size() == robot_->dof()) start = Eigen::Map<const Eigen::VectorXd>(simStart_.constData(), simStart_.size());
  if (!robot_ || !engine_->connectLink(spec, robot_, period, error, start)) {
    jogPanel_->setError(error);
    statusBar()->showMessage(tr("Not connected: %1").arg(error), 10000);
    return false;
  }
  liveSource_ = new coreqt::ArmStateSource(*engine_->armState(), 60.0, this);
  connect(liveSource_, &coreqt::ArmStateSource::armStateChanged, this, &MainWindow::showLiveState);
  jogPanel_->setConnected(true, engine_->linkName());
  explorerPanel_->setLiveAvailable(true);
  jitterPanel_->clear();
  liveSource_->poll();
  statusBar()->showMessage(tr("Engine running on %1").arg(engine_->linkName()), 5000);
  return true;
}

void MainWindow::disconnectEngine() {
  if (!engine_ || !engine_->connected()) return;
  delete liveSource_;
  liveSource_ = nullptr;
  engine_->disconnectLink();
  jogPanel_->setConnected(false, QString());
  explorerPanel_->setLiveAvailable(false);
  publishJoints(jointPanel_->jointValues());
}

void MainWindow::showLiveState(const QVector<double>& q) {
  jogPanel_->setJointValues(q);
  if (!jointPanel_->isEditing()) jointPanel_->setJointValues(q);
  if (QDateTime::currentMSecsSinceEpoch() < previewUntilMs_) return;
  showArmState(q);
}

void MainWindow::moveTo(const QVector<double>& target) {
  if (!robot_ || !engine_->connected()) return;
  try {
    const Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(target.constData(), target.size());
    engine_->post(engine::EngineCommand::run(std::make_shared<engine::MoveTo>(*robot_, t, jogPanel_->speedFraction())));
  } catch (const std::exception& e) {
    jogPanel_->setError(QString::fromStdString(e.what()));
  }
}

void MainWindow::runTrajectory() {
  const auto traj = trajectoryPanel_->currentTrajectory();
  if (!traj || !robot_ || !engine_->connected()) return;
  if (traj->dof() != robot_->dof()) return;
  Eigen::VectorXd first(traj->dof()), qd(traj->dof()), qdd(traj->dof());
  traj->evaluate(traj->startTime(), first, qd, qdd);
  try {
    auto lead = std::make_shared<engine::MoveTo>(*robot_, first, 0.3);
    auto follow = std::make_shared<engine::FollowTrajectory>(traj);
    engine_->post(engine::EngineCommand::run(std::make_shared<engine::Sequence>(lead, follow)));
    statusBar()->showMessage(tr("Running the %1 trajectory (%2 s) after a move to its start")
                                 .arg(trajectoryPanel_->currentMethodName())
                                 .arg(traj->endTime() - traj->startTime(), 0, 'f', 2),
                             5000);
  } catch (const std::exception& e) {
    jogPanel_->setError(QString::fromStdString(e.what()));
  }
}

void MainWindow::runNmpcLive(const QString& solver, const QString& horizon, const QVector<QVector4D>& spheres) {
  if (!robot_ || !engine_->connected()) return;
  try {
    const QVector<double> now = jogPanel_->jointValues();
    const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(now.constData(), now.size());
    std::shared_ptr<const trajectory::JointTrajectory> ref =
        trajectory::jointMove(*robot_, q0, control::sweepTarget(*robot_, q0), 0.5);
    nmpc::NmpcControllerOptions o;  // servo plant, budget 15 % of the period
    o.feed = vision_->feed();       // the cameras' obstacles, when they run
    nmpc::parseSolver(solver.toStdString(), o.nmpc.solver);
    nmpc::Horizon::parsePreset(horizon.toStdString(), o.nmpc.horizon);
    std::vector<nmpc::Sphere> obstacles;
    for (const auto& s : spheres) obstacles.push_back({Eigen::Vector3d(s.x(), s.y(), s.z()), s.w()});
    engine_->post(engine::EngineCommand::run(std::make_shared<nmpc::NmpcController>(robot_, ref,
                                                                                     std::vector<nmpc::JointBox>{},
                                                                                     obstacles, o)));
    statusBar()->showMessage(tr("NMPC (%1, horizon %2) running a %3 s sweep on the engine%4")
                                 .arg(solver, horizon)
                                 .arg(ref->endTime() - ref->startTime(), 0, 'f', 2)
                                 .arg(o.feed ? tr(", avoiding what the cameras see") : QString()),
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
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Record to"), QStringLiteral("run-%1.csv").arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))),
      tr("CSV (*.csv)"));
  QString error;
  if (path.isEmpty() || !engine_->startRecording(path, error)) {
    if (!path.isEmpty()) jogPanel_->setError(error);
    jogPanel_->setRecording(false);
    return;
  }
  statusBar()->showMessage(tr("Recording to %1 (and %1.json)").arg(path), 5000);
}

bool MainWindow::loadRobot(const QString& nameOrPath, bool quiet) {
  try {
    auto m = std::make_unique<model::RobotModel>(model::loadRobot(nameOrPath.toStdString()));
    if (m->dof() > engine::ArmState::kMaxJoints)
      throw model::ModelError(m->filePath, "/joints",
                              "the workbench drives at most " + std::to_string(engine::ArmState::kMaxJoints) + " joints");
    const bool wasSim = engine_->connected() && engine_->linkName().startsWith(QLatin1String("sim"));
    if (engine_->connected()) disconnectEngine();  // the engine runs one robot model
    robot_ = std::move(m);
    reconnectSim_ = wasSim;
    simStart_.clear();
  } catch (const std::exception& e) {
    if (!quiet)
      QMessageBox::critical(this, tr("Cannot load robot"),
                            tr("The robot was not loaded; %1 stays active.\n\n%2")
                                .arg(robot_ ? QString::fromStdString(robot_->displayName) : tr("no robot"),
                                     QString::fromStdString(e.what())));
    statusBar()->showMessage(tr("Robot not loaded: %1").arg(QString::fromStdString(e.what())), 10000);
    return false;
  }
  armView_->setRobot(*robot_);
  vision_->setRobot(*robot_);
  jointPanel_->setRobot(*robot_);
  jogPanel_->setRobot(*robot_);
  trajectoryPanel_->setRobot(*robot_);
  explorerPanel_->setRobot(QString::fromStdString(robot_->name));  // when it is a built-in one
  servoPanel_->setAxisCount(robot_->dof());
  encoderPanel_->setRobot(*robot_);
  const bool fromFile = nameOrPath.contains(QLatin1Char('/')) || nameOrPath.endsWith(QLatin1String(".json")) ||
                        nameOrPath.endsWith(QLatin1String(".urdf"));
  identPanel_->setRobot(fromFile ? QFileInfo(nameOrPath).absoluteFilePath() : nameOrPath, robot_->dof());
  engine_->setSimAxes({});  // identified axes belong to the robot they were identified on
  setWindowTitle(tr("Tracking Workbench - %1").arg(QString::fromStdString(robot_->displayName)));
  const bool isFile = nameOrPath.contains(QLatin1Char('/')) || nameOrPath.endsWith(QLatin1String(".json")) ||
                      nameOrPath.endsWith(QLatin1String(".urdf"));
  QSettings().setValue(QStringLiteral("robot/last"), isFile ? QFileInfo(nameOrPath).absoluteFilePath() : nameOrPath);
  refreshRobotSelector();
  publishJoints(jointPanel_->jointValues());
  armSource_->poll();  // show the new robot at once, not at the next tick
  if (reconnectSim_) connectEngine(QStringLiteral("sim"));
  reconnectSim_ = false;
  QString notes;
  for (const auto& n : robot_->importNotes) notes += QStringLiteral("; ") + QString::fromStdString(n);
  statusBar()->showMessage(tr("Loaded %1 (%2 joints) from %3%4")
                               .arg(QString::fromStdString(robot_->displayName))
                               .arg(robot_->dof())
                               .arg(QString::fromStdString(robot_->filePath), notes),
                           notes.isEmpty() ? 5000 : 15000);
  return true;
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
  const QString path = QFileDialog::getOpenFileName(this, tr("Open robot file"), QString(),
                                                    tr("Robot descriptions (*.json *.urdf);;All files (*)"));
  if (!path.isEmpty()) loadRobot(path);
}

void MainWindow::publishJoints(const QVector<double>& q) {
  engine::ArmState s;
  s.sequence = ++sequence_;
  s.dof = std::min<int>(q.size(), engine::ArmState::kMaxJoints);
  for (int i = 0; i < s.dof; ++i) s.q[i] = q[i];
  armState_.publish(s);
}

void MainWindow::showArmState(const QVector<double>& q) {
  if (!robot_ || q.size() != robot_->dof()) return;
  armView_->setJointValues(q);
  vision_->setPose(q);
  const Eigen::VectorXd qe = Eigen::Map<const Eigen::VectorXd>(q.constData(), q.size());
  poseLabel_->setText(widgets::poseText(kinematics::toolPose(*robot_, qe)));
}

void MainWindow::raisePanel(const QString& name) {
  if (auto* dock = findChild<QDockWidget*>(QStringLiteral("dock_") + name)) {
    dock->show();
    dock->raise();
  }
}

QString MainWindow::poseText() const { return poseLabel_->text(); }

void MainWindow::showEvent(QShowEvent* e) {
  QMainWindow::showEvent(e);
  if (!firstLayout_) return;
  firstLayout_ = false;
  // First start: give the 3D view most of the height and the panels room for their fields.
  QTimer::singleShot(50, this, [this] {
    auto* err = findChild<QDockWidget*>(QStringLiteral("dock_spline_errors"));
    auto* jitter = findChild<QDockWidget*>(QStringLiteral("dock_jitter"));
    auto* joints = findChild<QDockWidget*>(QStringLiteral("dock_joints"));
    if (err && jitter) resizeDocks({err, jitter}, {height() * 9 / 20, height() * 9 / 20}, Qt::Vertical);
    if (joints) resizeDocks({joints}, {470}, Qt::Horizontal);
  });
}

void MainWindow::closeEvent(QCloseEvent* e) {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  QMainWindow::closeEvent(e);
}

}  // namespace wb::app
