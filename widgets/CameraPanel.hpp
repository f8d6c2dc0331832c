// SPDX-License-Identifier: Apache-2.0
#pragma once
// Live views of the cell's cameras side by side, each with overlays that can be toggled
// (detected objects with centroids, the robot mask, edges, corners, the change mask, the
// fused obstacles reprojected), per camera fps, drops and processing time; the source and
// mode per camera; the synthetic scene's obstacles; the fused obstacles and fusion timing.
#include <QMap>
#include <QStringList>
#include <QVector>
#include <QWidget>

#include "CameraViewData.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace wb::widgets {

class CameraImage;

class CameraPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CameraPanel(QWidget* parent = nullptr);
  /// The source kinds the plugins offer (synthetic first) and their known locations.
  void setSourceKinds(const QStringList& kinds, const QMap<QString, QStringList>& locations);
  /// One row per camera: its name and what it runs now.
  void setCameras(const QStringList& names, const QVector<CameraChoice>& current);
  QVector<CameraChoice> choices() const;
  void setViews(const QVector<CameraViewData>& views);
  void setFused(const QVector<FusedObstacleData>& fused, const QString& fusionStats);
  void setStatus(const QString& text, bool error);

  /// "x,y,z,r; x,y,z,r" (m) -> spheres; false and a sentence naming the entry when malformed.
  static bool parseSpheres(const QString& text, QVector<QVector4D>& out, QString& error);
  /// The text parseSpheres reads back (a session's obstacles shown in the field).
  static QString sphereText(const QVector<QVector4D>& spheres);
  /// Show these obstacles in the field and place them (syntheticObstaclesChanged); false and
  /// the reason in the panel when parseSpheres refuses them.
  bool placeObstacles(const QVector<QVector4D>& spheres);

  bool showObjects() const;
  bool showMask() const;
  bool showEdges() const;
  bool showCorners() const;
  bool showChange() const;
  int viewCount() const { return views_.size(); }
  const CameraViewData& view(int i) const { return views_[i]; }
  int fusedCount() const { return fused_.size(); }
  /// The image of camera i as drawn, overlays included.
  QImage renderedView(int i) const;

 signals:
  void restartRequested(const QVector<CameraChoice>& choices);
  void backgroundRequested();
  void overlaysChanged(bool edges, bool corners);
  void syntheticObstaclesChanged(const QVector<QVector4D>& spheres);

 private:
  void applyObstacles();
  void refreshOverlays();

  QVector<CameraImage*> images_;
  QVector<QLabel*> statLabels_;
  QVector<QComboBox*> kindBoxes_, modeBoxes_;
  QVector<QLineEdit*> locationEdits_;
  QVector<QLabel*> nameLabels_;
  QWidget* sourceGrid_ = nullptr;
  QCheckBox *objects_, *mask_, *edges_, *corners_, *change_, *fusedBox_;
  QLineEdit* obstacles_;
  QLabel* status_;
  QLabel* fusionStats_;
  QTableWidget* fusedTable_;
  QPushButton *restart_, *background_;
  QStringList kinds_;
  QMap<QString, QStringList> locations_;
  QVector<CameraViewData> views_;
  QVector<FusedObstacleData> fused_;
};

}  // namespace wb::widgets
