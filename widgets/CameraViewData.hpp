// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the camera panel shows of one camera: plain Qt data (no OpenCV), filled by the app's
// vision bridge.
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QVector>
#include <QVector4D>

namespace wb::widgets {

struct CameraViewData {
  QString name, source;
  QImage image;                   ///< the frame (RGB888)
  QImage armMask, edges, change;  ///< Grayscale8 overlays; null when not computed
  QVector<QRectF> boxes;          ///< detected objects (px)
  QVector<QPointF> centroids;     ///< their centroids (px)
  QVector<QPointF> corners;       ///< FAST corners (px), when asked for
  QVector<QPointF> fused;         ///< the fused obstacles' centres projected into this view (px)
  double fps = 0, processMs = 0;
  quint64 frames = 0, dropped = 0;
  bool running = false;
  QString error;
  QVector<QPair<QString, double>> stageMs;  ///< the pipeline's stages, ms
};

/// A fused obstacle as the panel lists it.
struct FusedObstacleData {
  QVector4D sphere;  ///< centre x, y, z and radius [m]
  int cameras = 0;
  double residualPx = 0;
  bool stale = false;
};

/// What the operator picked for one camera.
struct CameraChoice {
  QString kind;      ///< synthetic, file, v4l2
  QString location;  ///< device or path
  QString mode;      ///< "320x240@50"
};

}  // namespace wb::widgets
