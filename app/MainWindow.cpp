#include "MainWindow.hpp"

#include <QAction>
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
#include "ArmView.hpp"
#include "JointPanel.hpp"
#include "PoseText.hpp"
#include "SplineErrorPanel.hpp"
#include "TrajectoryPanel.hpp"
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
  tabifyDockWidget(jointDock, trajDock);
  jointDock->raise();

  connect(trajectoryPanel_, &widgets::TrajectoryPanel::studyChanged, this,
          [this](std::shared_ptr<const trajectory::StudyResult> s) {
            splineErrorPanel_->setStudy(s);
            armView_->setTrajectoryOverlay(s);
          });
  connect(trajectoryPanel_, &widgets::TrajectoryPanel::animatedJoints, this, [this](const QVector<double>& q) {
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

  poseLabel_ = new QLabel;
  poseLabel_->setObjectName(QStringLiteral("poseLabel"));
  statusBar()->addPermanentWidget(poseLabel_);

  armSource_ = new coreqt::ArmStateSource(armState_, 60.0, this);
  connect(armSource_, &coreqt::ArmStateSource::armStateChanged, this, &MainWindow::showArmState);
  connect(jointPanel_, &widgets::JointPanel::jointsChanged, this, &MainWindow::publishJoints);

  QSettings settings;
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  if (!settings.contains(QStringLiteral("window/geometry"))) resize(1400, 900);
  firstLayout_ = !settings.contains(QStringLiteral("window/state"));
}

MainWindow::~MainWindow() = default;

bool MainWindow::loadRobot(const QString& nameOrPath, bool quiet) {
  try {
    auto m = std::make_unique<model::RobotModel>(model::loadRobot(nameOrPath.toStdString()));
    if (m->dof() > engine::ArmState::kMaxJoints)
      throw model::ModelError(m->filePath, "/joints",
                              "the workbench drives at most " + std::to_string(engine::ArmState::kMaxJoints) + " joints");
    robot_ = std::move(m);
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
  jointPanel_->setRobot(*robot_);
  trajectoryPanel_->setRobot(*robot_);
  setWindowTitle(tr("Tracking Workbench - %1").arg(QString::fromStdString(robot_->displayName)));
  const bool isFile = nameOrPath.contains(QLatin1Char('/')) || nameOrPath.endsWith(QLatin1String(".json"));
  QSettings().setValue(QStringLiteral("robot/last"), isFile ? QFileInfo(nameOrPath).absoluteFilePath() : nameOrPath);
  refreshRobotSelector();
  publishJoints(jointPanel_->jointValues());
  armSource_->poll();  // show the new robot at once, not at the next tick
  statusBar()->showMessage(tr("Loaded %1 (%2 joints) from %3")
                               .arg(QString::fromStdString(robot_->displayName))
                               .arg(robot_->dof())
                               .arg(QString::fromStdString(robot_->filePath)),
                           5000);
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
                                                    tr("Robot descriptions (*.json);;All files (*)"));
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
    auto* joints = findChild<QDockWidget*>(QStringLiteral("dock_joints"));
    if (err) resizeDocks({err}, {height() * 2 / 5}, Qt::Vertical);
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
