// SPDX-License-Identifier: Apache-2.0
#include "VisionBridge.hpp"

#include "ArmView.hpp"
#include "model/RobotModel.hpp"
#include "vision/CameraFile.hpp"
#include "vision/VisionRig.hpp"

namespace wb::app {

namespace {
QImage toQImage(const cv::Mat& m) {
  if (m.empty()) return {};
  if (m.type() == CV_8UC3)
    return QImage(m.data, m.cols, m.rows, static_cast<int>(m.step), QImage::Format_BGR888).convertToFormat(QImage::Format_RGB888);
  if (m.type() == CV_8UC1) return QImage(m.data, m.cols, m.rows, static_cast<int>(m.step), QImage::Format_Grayscale8).copy();
  return {};
}
}  // namespace

VisionBridge::VisionBridge(widgets::CameraPanel* panel, widgets::ArmView* view, QObject* parent)
    : QObject(parent), panel_(panel), view_(view) {
  plugins_.load();
  try {
    rigCameras_ = vision::loadDefaultRig();
  } catch (const std::exception& e) {
    rigCameras_ = vision::defaultRig();  // the files are the same rig; say why they were not read
    panel_->setStatus(tr("Camera files not read (%1); using the built-in rig").arg(QString::fromStdString(e.what())), true);
  }
  QMap<QString, QStringList> locations;
  for (const QString& k : plugins_.kinds()) {
    QStringList l;
    for (const auto& s : plugins_.factory(k.toStdString())->locations()) l << QString::fromStdString(s);
    locations[k] = l;
  }
  panel_->setSourceKinds(plugins_.kinds(), locations);
  QStringList names;
  QVector<widgets::CameraChoice> current;
  for (const auto& c : rigCameras_) {
    names << QString::fromStdString(c.name);
    current.push_back({QStringLiteral("synthetic"), QString(), QStringLiteral("320x240@50")});
  }
  panel_->setCameras(names, current);
  if (plugins_.kinds().isEmpty())
    panel_->setStatus(tr("No camera plugins found in %1").arg(plugins_.searchPath().join(QStringLiteral(", "))), true);
  connect(panel_, &widgets::CameraPanel::restartRequested, this, [this](const QVector<widgets::CameraChoice>& c) {
    QString error;
    start(c, error);
  });
  connect(panel_, &widgets::CameraPanel::backgroundRequested, this, [this] {
    if (!rig_) return;
    for (int i = 0; i < rig_->cameraCount(); ++i) rig_->camera(i).requestBackground();
  });
  connect(panel_, &widgets::CameraPanel::overlaysChanged, this, [this](bool edges, bool corners) {
    wantEdges_ = edges;
    wantCorners_ = corners;
    if (!rig_) return;
    for (int i = 0; i < rig_->cameraCount(); ++i) rig_->camera(i).setOverlays(edges, corners);
  });
  connect(panel_, &widgets::CameraPanel::syntheticObstaclesChanged, this, &VisionBridge::setSyntheticObstacles);
  // The panel's default obstacle is in the cell from the start.
  QVector<QVector4D> initial;
  QString ignored;
  widgets::CameraPanel::parseSpheres(QStringLiteral("0.35, 0.25, 0.06, 0.05"), initial, ignored);
  synthetic_ = initial;

  QVector<QVector<QVector3D>> frusta;
  for (const auto& c : rigCameras_) {
    QVector<QVector3D> f;
    const Eigen::Vector3d o = c.centre();
    f << QVector3D(float(o.x()), float(o.y()), float(o.z()));
    for (const auto& px :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(c.width, 0), Eigen::Vector2d(c.width, c.height), Eigen::Vector2d(0, c.height)}) {
      const Eigen::Vector3d p = o + 0.3 * c.ray(px).dir;
      f << QVector3D(float(p.x()), float(p.y()), float(p.z()));
    }
    frusta << f;
  }
  view_->setCameraFrusta(frusta);
  timer_.setInterval(66);
  connect(&timer_, &QTimer::timeout, this, &VisionBridge::poll);
}

VisionBridge::~VisionBridge() { stop(); }

void VisionBridge::setRobot(const model::RobotModel& m) {
  const bool wasRunning = running();
  stop();
  robot_ = std::make_unique<model::RobotModel>(m);
  pose_.clear();
  if (wasRunning) {
    QString error;
    start(choices_, error);
  }
}

bool VisionBridge::running() const { return rig_ && rig_->running(); }

std::shared_ptr<world::ObstacleFeed> VisionBridge::feed() const { return running() ? rig_->feed() : nullptr; }

void VisionBridge::stop() {
  timer_.stop();
  if (rig_) rig_->stop();
  rig_.reset();
  fusedSpheres_.clear();
  if (view_) view_->setFusedObstacles({});
}

bool VisionBridge::restore(const QVector<widgets::CameraChoice>& choices, const QVector<QVector4D>& obstacles,
                           QString& error) {
  QStringList names;
  for (const auto& c : rigCameras_) names << QString::fromStdString(c.name);
  QVector<widgets::CameraChoice> shown = choices;
  while (shown.size() < names.size()) shown.push_back({QStringLiteral("synthetic"), QString(), QStringLiteral("320x240@50")});
  shown.resize(names.size());
  QStringList problems;
  if (choices.size() > names.size())
    problems << tr("the session names %1 cameras, the rig has %2: the first %2 are used").arg(choices.size()).arg(names.size());
  panel_->setCameras(names, shown);
  if (!panel_->placeObstacles(obstacles)) problems << tr("the synthetic obstacles were not placed (see the Cameras panel)");
  QString why;
  if (running() && !start(shown, why)) problems << why;
  error = problems.join(QStringLiteral("; "));
  return problems.isEmpty();
}

bool VisionBridge::start(const QVector<widgets::CameraChoice>& requested, QString& error) {
  if (!robot_) {
    error = tr("no robot loaded");
    panel_->setStatus(error, true);
    return false;
  }
  QVector<widgets::CameraChoice> choices = requested;
  if (choices.isEmpty())
    for (std::size_t i = 0; i < rigCameras_.size(); ++i)
      choices.push_back({QStringLiteral("synthetic"), QString(), QStringLiteral("320x240@50")});
  // Every choice is checked before anything stops: a typing mistake changes nothing.
  auto rig = std::make_unique<vision::VisionRig>(*robot_);
  QStringList problems;
  std::vector<std::pair<std::unique_ptr<vision::CameraSource>, vision::Camera>> sources;
  for (int i = 0; i < choices.size() && i < static_cast<int>(rigCameras_.size()); ++i) {
    const auto& ch = choices[i];
    const auto* f = plugins_.factory(ch.kind.toStdString());
    const QString cam = QString::fromStdString(rigCameras_[static_cast<std::size_t>(i)].name);
    if (!f) {
      problems << tr("%1: no '%2' camera plugin (found: %3)").arg(cam, ch.kind, plugins_.kinds().join(QStringLiteral(", ")));
      continue;
    }
    vision::SourceSpec spec;
    spec.kind = ch.kind.toStdString();
    spec.location = ch.location.toStdString();
    if (!vision::SourceMode::parse(ch.mode.toStdString(), spec.mode)) {
      problems << tr("%1: mode '%2' is not WxH@fps (e.g. 320x240@50)").arg(cam, ch.mode);
      continue;
    }
    spec.robot = robot_.get();
    spec.scene = rig->scene();
    spec.camera = rigCameras_[static_cast<std::size_t>(i)];
    spec.sceneOptions = vision::litCell();  // shading, shadows, noise, a drifting exposure
    spec.seed = static_cast<unsigned>(i + 1);
    std::string e;
    auto source = f->create(spec, e);
    if (!source) {
      problems << cam + QStringLiteral(": ") + QString::fromStdString(e);
      continue;
    }
    sources.emplace_back(std::move(source), spec.camera);
  }
  if (!problems.isEmpty()) {
    error = problems.join(QStringLiteral("\n"));
    panel_->setStatus(tr("Cameras not changed: %1").arg(error), true);
    return false;
  }
  stop();
  choices_ = choices;
  rig_ = std::move(rig);
  for (auto& [source, camera] : sources) rig_->addCamera(std::move(source), camera);
  setSyntheticObstacles(synthetic_);
  if (pose_.size() == robot_->dof()) setPose(pose_);
  else rig_->scene()->setPose(robot_->readyPose());
  std::string e;
  const bool ok = rig_->start(e);  // cameras that cannot open (missing, busy) are named in e
  for (int i = 0; i < rig_->cameraCount(); ++i) rig_->camera(i).setOverlays(wantEdges_, wantCorners_);
  error = QString::fromStdString(e);
  if (!ok) {
    rig_.reset();
    panel_->setStatus(tr("Cameras not running: %1").arg(error), true);
    panel_->setViews({});
    return false;
  }
  panel_->setStatus(error.isEmpty() ? tr("%1 cameras running").arg(rig_->cameraCount())
                                    : tr("Running without some cameras: %1").arg(error),
                    !error.isEmpty());
  timer_.start();
  return true;
}

void VisionBridge::setPose(const QVector<double>& q) {
  pose_ = q;
  if (rig_ && robot_ && q.size() == robot_->dof())
    rig_->scene()->setPose(Eigen::Map<const Eigen::VectorXd>(q.constData(), q.size()));
}

void VisionBridge::setSyntheticObstacles(const QVector<QVector4D>& spheres) {
  synthetic_ = spheres;
  if (!rig_) return;
  std::vector<vision::SceneSphere> s;
  const cv::Scalar colours[] = {{200, 60, 40}, {40, 60, 200}, {200, 40, 200}, {40, 200, 220}};
  for (int i = 0; i < spheres.size(); ++i)
    s.push_back({Eigen::Vector3d(spheres[i].x(), spheres[i].y(), spheres[i].z()), spheres[i].w(), colours[i % 4]});
  rig_->scene()->setObstacles(std::move(s));
}

void VisionBridge::poll() {
  if (!rig_) return;
  const vision::RigSnapshot snap = rig_->snapshot();
  QVector<widgets::CameraViewData> views;
  for (int i = 0; i < rig_->cameraCount(); ++i) {
    const vision::CameraWorker& w = rig_->camera(i);
    const vision::CameraStats st = w.stats();
    widgets::CameraViewData v;
    v.name = QString::fromStdString(w.camera().name);
    v.source = QString::fromStdString(w.describe());
    v.fps = st.fps;
    v.processMs = st.processMs;
    v.frames = st.frames;
    v.dropped = st.dropped;
    v.running = st.running;
    v.error = QString::fromStdString(st.error);
    vision::CameraResult r;
    const bool have = w.latest(r);
    if (have) {
      v.image = toQImage(r.frame.image);
      v.armMask = toQImage(r.armMask);
      v.edges = toQImage(r.edges);
      v.change = toQImage(r.change);
      for (const auto& b : r.blobs) {
        v.boxes << QRectF(b.box.x, b.box.y, b.box.width, b.box.height);
        v.centroids << QPointF(b.centroid.x(), b.centroid.y());
      }
      for (const auto& c : r.corners) v.corners << QPointF(c.x, c.y);
      v.stageMs = {{tr("table"), r.times.table * 1e3},
                   {tr("mask"), r.times.mask * 1e3},
                   {tr("edges"), r.times.edges * 1e3},
                   {tr("diff"), r.times.difference * 1e3},
                   {tr("shadows"), r.times.shadows * 1e3},
                   {tr("blobs"), r.times.blobs * 1e3}};
    }
    for (const auto& o : snap.objects) {
      Eigen::Vector2d px;
      if ((have ? r.camera : w.camera()).project(o.centre, px)) v.fused << QPointF(px.x(), px.y());
    }
    views << v;
  }
  panel_->setViews(views);
  QVector<widgets::FusedObstacleData> fused;
  QVector<QVector4D> spheres;
  for (const auto& o : snap.objects) {
    const QVector4D s(float(o.centre.x()), float(o.centre.y()), float(o.centre.z()), float(o.radius));
    fused.push_back({s, o.cameras, o.reprojection, o.stale});
    spheres << s;
  }
  panel_->setFused(fused, tr("fusion: %1 rounds, %2 without every camera, every %3 ms (jitter %4 ms), %5 ms per round")
                              .arg(snap.rounds)
                              .arg(snap.timeouts)
                              .arg(snap.periodMs, 0, 'f', 1)
                              .arg(snap.jitterMs, 0, 'f', 2)
                              .arg(snap.fusionMs, 0, 'f', 3));
  fusedSpheres_ = spheres;
  if (view_) view_->setFusedObstacles(spheres);
  emit fusedChanged(spheres);
}

}  // namespace wb::app
