// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cameras in the GUI: runs the vision rig (a thread per camera and the fusion) with the
// sources the operator picked, converts its results to QImage and plain data for the camera
// panel and the 3D view, and hands the fused obstacles' feed to the engine's NMPC. The only
// place where OpenCV images meet Qt.
#include <QObject>
#include <QPointer>
#include <QTimer>
#include <QVector>
#include <QVector4D>
#include <memory>

#include "CameraPanel.hpp"
#include "CameraPlugins.hpp"
#include "world/ObstacleFeed.hpp"

namespace wb::model {
struct RobotModel;
}
namespace wb::vision {
class VisionRig;
struct Camera;
}  // namespace wb::vision

namespace wb::widgets {
class ArmView;
}

namespace wb::app {

class VisionBridge : public QObject {
  Q_OBJECT
 public:
  VisionBridge(widgets::CameraPanel* panel, widgets::ArmView* view, QObject* parent = nullptr);
  ~VisionBridge() override;

  /// The arm the cameras see and mask (copied); restarts running cameras.
  void setRobot(const model::RobotModel& m);
  /// Start the rig: three synthetic cameras when `choices` is empty. False and the reasons
  /// (shown in the panel too) when fewer than two cameras run.
  bool start(const QVector<widgets::CameraChoice>& choices, QString& error);
  void stop();
  bool running() const;
  void setPose(const QVector<double>& q);
  void setSyntheticObstacles(const QVector<QVector4D>& spheres);
  QVector<QVector4D> syntheticObstacles() const { return synthetic_; }
  /// The sources chosen in the panel (what the next start uses).
  QVector<widgets::CameraChoice> choices() const { return panel_->choices(); }
  /// A session's cameras: the panel shows the sources, the obstacles are placed, and cameras
  /// that run restart with the sources. False and why when that is refused (what ran keeps
  /// running, as a start from the panel would).
  bool restore(const QVector<widgets::CameraChoice>& choices, const QVector<QVector4D>& obstacles, QString& error);
  /// The fused obstacles for the engine's NMPC; null when the cameras are not running.
  std::shared_ptr<world::ObstacleFeed> feed() const;
  /// Read the rig now (tests; the timer does this at 15 Hz).
  void poll();
  const CameraPlugins& plugins() const { return plugins_; }
  QVector<QVector4D> fusedSpheres() const { return fusedSpheres_; }

 signals:
  void fusedChanged(const QVector<QVector4D>& spheres);

 private:
  widgets::CameraPanel* panel_;
  QPointer<widgets::ArmView> view_;  // as the window closes, its view may go before this bridge
  CameraPlugins plugins_;
  std::unique_ptr<model::RobotModel> robot_;
  std::vector<vision::Camera> rigCameras_;
  std::unique_ptr<vision::VisionRig> rig_;
  QVector<widgets::CameraChoice> choices_;
  QVector<QVector4D> synthetic_, fusedSpheres_;
  QVector<double> pose_;
  bool wantEdges_ = false, wantCorners_ = false;
  QTimer timer_;
};

}  // namespace wb::app
