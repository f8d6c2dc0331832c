// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QElapsedTimer>
#include <cstdint>
#include <QImage>
#include <QTimer>
#include <QVector>
#include <QVector3D>
#include <QVector4D>
#include <QWidget>
#include <memory>
#include <vtkSmartPointer.h>
#include <vector>

#include "kinematics/KinematicsWorkspace.hpp"
#include "model/RobotModel.hpp"
#include "trajectory/Study.hpp"

class QLabel;
class QVTKOpenGLStereoWidget;
class vtkActor;
class vtkAxesActor;
class vtkGenericOpenGLRenderWindow;
class vtkPoints;
class vtkPolyData;
class vtkProp;
class vtkRenderer;

namespace wb::widgets {

/// 3D view of the arm (VTK): links as tubes between frames, joint axes as short cylinders,
/// base and tool frames, a floor grid. Mouse: left orbits, middle pans, right or wheel zooms.
class ArmView : public QWidget {
  Q_OBJECT
 public:
  explicit ArmView(QWidget* parent = nullptr);
  ~ArmView() override;
  void setRobot(const model::RobotModel& m);
  void setJointValues(const QVector<double>& q);
  /// The joint values the arm is drawn at (SI).
  QVector<double> jointValues() const { return QVector<double>(q_.data(), q_.data() + q_.size()); }
  /// The ghost's joint values (SI), whether or not it is shown.
  QVector<double> ghostJointValues() const { return QVector<double>(ghostQ_.data(), ghostQ_.data() + ghostQ_.size()); }
  /// Draw a study over the arm: the reference path (white), its knots, and each method's tool
  /// path in the method's colour. nullptr clears it.
  void setTrajectoryOverlay(std::shared_ptr<const trajectory::StudyResult> study);
  int overlayCurveCount() const { return static_cast<int>(overlay_.size()); }
  /// Draw a robot program: its planned tool path (cyan) and its points with their names
  /// (m, base frame). Empty lists clear it.
  void setProgramOverlay(const std::vector<Eigen::Vector3d>& path, const std::vector<std::pair<QString, Eigen::Vector3d>>& points);
  int programPointCount() const { return programPoints_; }
  bool programPathShown() const { return programPath_; }
  /// The full-horizon MPC's planned tool path (magenta), refreshed as it replans; empty clears it.
  void setPlannedPath(const std::vector<Eigen::Vector3d>& path);
  bool plannedPathShown() const { return plannedActor_ != nullptr; }
  /// Obstacle spheres (centre x, y, z and radius w, m, base frame), drawn translucent red;
  /// kept across robot changes. An empty list clears them.
  void setObstacles(const QVector<QVector4D>& spheres);
  int obstacleCount() const { return static_cast<int>(obstacleActors_.size()); }
  /// The cameras' fused obstacles (same layout), drawn translucent amber beside the typed ones.
  void setFusedObstacles(const QVector<QVector4D>& spheres);
  int fusedObstacleCount() const { return static_cast<int>(fusedActors_.size()); }
  /// Camera frusta: per camera its centre then the four corners of its image at 0.25 m depth
  /// (m, base frame), drawn as thin grey pyramids.
  void setCameraFrusta(const QVector<QVector<QVector3D>>& frusta);
  int frustumCount() const { return static_cast<int>(frusta_.size()); }
  /// Link visuals drawn (meshes and shapes from the robot file); 0 = the stick figure.
  int visualCount() const { return static_cast<int>(visualActors_.size()); }
  bool stickFigureShown() const;
  /// A translucent second arm labelled PREVIEW at q (a trajectory played without moving the
  /// real arm); the live arm stays drawn as it is.
  void setGhost(const QVector<double>& q);
  void clearGhost();
  bool ghostShown() const;
  /// A banner over the view and a red frame around it while the engine is stopped; empty hides.
  void setStopBanner(const QString& text);
  QString stopBanner() const;
  /// A replay's banner above the view (the recording and its time); empty: none. While it
  /// shows, the arm drawn is the recording's and the ghost its commanded pose.
  void setReplayBanner(const QString& text);
  QString replayBanner() const;
  /// The rendered 3D image (renders first; read from the screen while the view is on it).
  QImage grabView();
  QVTKOpenGLStereoWidget* vtkWidget() const { return vtk_; }
  /// The main window `top` as an image with the 3D view in it (a plain grab() leaves the
  /// native OpenGL window out).
  QImage grabWithView(QWidget* top);
  /// Whether the 3D image is on screen and has been drawn (a screenshot before that would
  /// show an empty view: the native window appears a moment after the main window).
  bool viewReady() const;
  /// Frames drawn so far (the soak's frame rate).
  std::uint64_t frames() const { return frames_; }
  /// ms: the shortest time between two frames (longer on a software OpenGL renderer).
  int minFrameMs() const;
  /// Whether OpenGL renders in software (known after the first frame).
  bool softwareRenderer() const { return softwareGl_ == 1; }
  /// Whether the next frame is drawn with edge smoothing (FXAA).
  bool smoothed() const;

 public slots:
  void resetView();

 signals:
  /// Frames per second the view draws at most, once the renderer is known (the live joint
  /// values need not arrive faster).
  void frameRateKnown(double hz);

 private:
  void rebuildScene();
  void updatePose();
  /// Ask for a frame: every change within one event-loop pass draws once, at most every
  /// minFrameMs() (software OpenGL makes each frame costly; nothing changed, nothing drawn).
  void render();
  void renderNow();
  static constexpr int kMinFrameMs = 16;          // a graphics card: the screen's rate
  static constexpr int kMinFrameMsSoftware = 66;  // a software renderer: 15 frames/s
  static constexpr int kSettleMs = 250;           // no frame for this long: one smoothed frame
  int softwareGl_ = -1;                           // unknown until the first frame
  bool posePending_ = false;                      // joint values not yet put into the scene
  QTimer settle_;
  /// m: camera estimates that moved less than this are not redrawn.
  static constexpr float kUnseenMove = 1e-3f;
  bool renderQueued_ = false;
  QElapsedTimer lastFrame_;
  std::uint64_t frames_ = 0;

  std::unique_ptr<model::RobotModel> model_;
  std::unique_ptr<kinematics::KinematicsWorkspace> ws_, ghostWs_;
  Eigen::VectorXd ghostQ_;
  vtkSmartPointer<vtkPoints> ghostPoints_;
  vtkSmartPointer<vtkPolyData> ghost_;
  vtkSmartPointer<vtkActor> ghostActor_;
  QLabel* ghostLabel_ = nullptr;
  QLabel* stopLabel_ = nullptr;
  QLabel* replayLabel_ = nullptr;
  void addGhostActor();
  void updateGhost();
  Eigen::VectorXd q_;
  QVTKOpenGLStereoWidget* vtk_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkPoints> chainPoints_;
  vtkSmartPointer<vtkPolyData> chain_;
  vtkSmartPointer<vtkActor> chainActor_, floorActor_;
  std::vector<vtkSmartPointer<vtkActor>> jointActors_;
  std::vector<vtkSmartPointer<vtkActor>> overlay_;
  std::vector<vtkSmartPointer<vtkProp>> programActors_;
  int programPoints_ = 0;
  bool programPath_ = false;
  vtkSmartPointer<vtkActor> plannedActor_;
  std::vector<vtkSmartPointer<vtkActor>> obstacleActors_;
  QVector<QVector4D> obstacles_, fused_;
  QVector<QVector<QVector3D>> frusta_;
  std::vector<vtkSmartPointer<vtkActor>> frustumActors_, fusedActors_;
  void addObstacleActors();
  void redrawObstacles();
  void addFrustumActors();
  void addVisualActors();
  struct VisualActor {
    vtkSmartPointer<vtkActor> actor;
    int link;
    math::Transform origin;
    Eigen::Vector3d scale;
  };
  std::vector<VisualActor> visualActors_;
  vtkSmartPointer<vtkAxesActor> baseAxes_, toolAxes_;
  double scale_ = 1.0;     // characteristic robot size [m]
  double pedestal_ = 0.0;  // height of the drawn column under frame 0 [m]
  double height_ = 0.0;    // how high the arm stands in the pose it was shown in first [m]
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ(), side_ = Eigen::Vector3d::UnitX();
};

}  // namespace wb::widgets
