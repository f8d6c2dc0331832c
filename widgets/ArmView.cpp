// SPDX-License-Identifier: Apache-2.0
#include "ArmView.hpp"

#include <QLabel>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QCoreApplication>
#include <QPainter>
#include <QScreen>
#include <QTimer>
#include <cmath>
#include <QToolButton>
#include <QHBoxLayout>
#include <QVBoxLayout>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>
#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkTextProperty.h>
#include <vtkAxesActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCylinderSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkObjectFactory.h>
#include <vtkMatrix4x4.h>
#include <vtkPlaneSource.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyLine.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkRenderStepsPass.h>
#include <vtkTransform.h>
#include <vtkTubeFilter.h>

#include <vtkCubeSource.h>
#include <vtkPolyDataNormals.h>
#include <vtkSphereSource.h>

#include "MethodStyle.hpp"
#include "kinematics/ForwardKinematics.hpp"

namespace wb::widgets {

namespace {
/// The trackball camera on the mouse only: VTK's letter keys (w/s wireframe and surface, 3
/// stereo, e/q exit, p pick ...) are not the workbench's, and a person typing while the view
/// has focus must not change how the arm is drawn.
class MouseOnlyStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static MouseOnlyStyle* New();
  vtkTypeMacro(MouseOnlyStyle, vtkInteractorStyleTrackballCamera)
  void OnChar() override {}
  void OnKeyPress() override {}
};
vtkStandardNewMacro(MouseOnlyStyle);
}  // namespace
namespace {

vtkSmartPointer<vtkMatrix4x4> toVtk(const math::Transform& T) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, M(r, c));
  return m;
}

// A rotation taking VTK's cylinder axis (+y) onto `axis`.
math::Transform cylinderAlong(const Eigen::Vector3d& axis, const Eigen::Vector3d& at) {
  math::Transform T;
  T.R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), axis).toRotationMatrix();
  T.p = at;
  return T;
}

// The arm as one tube through base, (axis point, frame) per joint, and tool: 2n + 2 points.
vtkSmartPointer<vtkActor> makeChainTube(int n, double radius, vtkSmartPointer<vtkPoints>& points,
                                        vtkSmartPointer<vtkPolyData>& poly) {
  points = vtkSmartPointer<vtkPoints>::New();
  points->SetNumberOfPoints(2 * n + 2);
  auto line = vtkSmartPointer<vtkPolyLine>::New();
  line->GetPointIds()->SetNumberOfIds(2 * n + 2);
  for (int k = 0; k < 2 * n + 2; ++k) line->GetPointIds()->SetId(k, k);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->InsertNextCell(line);
  poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(cells);
  auto tube = vtkSmartPointer<vtkTubeFilter>::New();
  tube->SetInputData(poly);
  tube->SetRadius(radius);
  tube->SetNumberOfSides(16);
  tube->CappingOn();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(tube->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

// The chain's points from a forward-kinematics workspace.
void setChainPoints(const kinematics::KinematicsWorkspace& ws, int n, vtkPoints* points, vtkPolyData* poly) {
  auto set = [&](int k, const Eigen::Vector3d& p) { points->SetPoint(k, p.x(), p.y(), p.z()); };
  set(0, ws.frames[0].p);
  for (int i = 0; i < n; ++i) {
    set(1 + 2 * i, ws.axisPoint[static_cast<std::size_t>(i)]);
    set(2 + 2 * i, ws.frames[static_cast<std::size_t>(i) + 1].p);
  }
  set(2 * n + 1, ws.tool.p);
  points->Modified();
  poly->Modified();
}


// An unlit polyline through the points (tool paths drawn over the scene).
vtkSmartPointer<vtkActor> polylineActor(const std::vector<Eigen::Vector3d>& pts, double r, double g, double b,
                                        float width) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto line = vtkSmartPointer<vtkPolyLine>::New();
  line->GetPointIds()->SetNumberOfIds(static_cast<vtkIdType>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k) {
    points->InsertNextPoint(pts[k].x(), pts[k].y(), pts[k].z());
    line->GetPointIds()->SetId(static_cast<vtkIdType>(k), static_cast<vtkIdType>(k));
  }
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->InsertNextCell(line);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(cells);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  actor->GetProperty()->SetLineWidth(width);
  actor->GetProperty()->LightingOff();
  return actor;
}

// A small marker ball (knots, program points).
vtkSmartPointer<vtkActor> markerActor(const Eigen::Vector3d& x, double radius, double r, double g, double b) {
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetCenter(x.x(), x.y(), x.z());
  sphere->SetRadius(radius);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  return actor;
}
}  // namespace

ArmView::ArmView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);

  // The labels sit beside the 3D image, not over it: the image is a native OpenGL window
  // (below), which would cover any widget placed on top of it.
  auto* bar = new QWidget(this);
  bar->setObjectName(QStringLiteral("armViewBar"));
  auto* barLayout = new QHBoxLayout(bar);
  barLayout->setContentsMargins(4, 2, 4, 2);
  auto* reset = new QToolButton(bar);
  reset->setText(tr("Reset view"));
  reset->setToolTip(tr("Frame the whole arm again (mouse: left orbit, middle pan, right/wheel zoom)"));
  reset->setObjectName(QStringLiteral("resetView"));
  connect(reset, &QToolButton::clicked, this, &ArmView::resetView);
  barLayout->addWidget(reset);
  barLayout->addStretch(1);
  ghostLabel_ = new QLabel(tr("PREVIEW — the arm does not move"), bar);
  ghostLabel_->setObjectName(QStringLiteral("previewLabel"));
  ghostLabel_->setStyleSheet(
      QStringLiteral("background: rgb(30, 90, 160); color: white; font-weight: bold; padding: 2px 10px"));
  ghostLabel_->hide();
  barLayout->addWidget(ghostLabel_);
  replayLabel_ = new QLabel(bar);
  replayLabel_->setObjectName(QStringLiteral("replayLabel"));
  replayLabel_->setStyleSheet(
      QStringLiteral("background: rgb(106, 27, 154); color: white; font-weight: bold; padding: 2px 10px"));
  replayLabel_->hide();
  barLayout->addWidget(replayLabel_);
  layout->addWidget(bar);

  stopLabel_ = new QLabel(this);
  stopLabel_->setObjectName(QStringLiteral("stopBanner"));
  stopLabel_->setAlignment(Qt::AlignCenter);
  stopLabel_->setWordWrap(true);
  stopLabel_->setStyleSheet(
      QStringLiteral("background: rgb(198, 40, 40); color: white; font-weight: bold; font-size: 15px; padding: 6px"));
  stopLabel_->hide();
  layout->addWidget(stopLabel_);

  // A native OpenGL window in a container rather than an OpenGL widget: with an OpenGL
  // widget in it, Qt composes the whole main window through OpenGL on every repaint of any
  // plot or label, which on a software renderer costs most of a core with the arm at rest.
  vtk_ = new QVTKOpenGLStereoWidget(this);
  vtk_->setObjectName(QStringLiteral("armView3d"));
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  // No multisampling: with a software OpenGL renderer (most lab PCs under a VM, CI) an 8x
  // multisampled frame costs twice a plain one; FXAA smooths the edges for a fraction of it.
  window_->SetMultiSamples(0);
  vtk_->setRenderWindow(window_);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.16, 0.18, 0.22);
  renderer_->SetBackground2(0.42, 0.46, 0.52);
  renderer_->UseFXAAOn();
  // The plain sequence of passes: translucent shapes (obstacles, the preview arm) blended in
  // order instead of VTK's default order-independent pass, whose extra buffers and copies
  // cost a software renderer a fifth of a core while the arm moves; the few shapes here
  // rarely overlap.
  renderer_->SetPass(vtkSmartPointer<vtkRenderStepsPass>::New());
  window_->AddRenderer(renderer_);
  auto style = vtkSmartPointer<MouseOnlyStyle>::New();
  window_->GetInteractor()->SetInteractorStyle(style);
  layout->addWidget(vtk_, 1);
  settle_.setSingleShot(true);
  settle_.setInterval(kSettleMs);
  connect(&settle_, &QTimer::timeout, this, [this] {
    if (renderer_->GetUseFXAA()) return;
    renderer_->UseFXAAOn();
    renderNow();
  });
  setAutoFillBackground(true);
  setMinimumSize(240, 180);
}

ArmView::~ArmView() = default;

void ArmView::setRobot(const model::RobotModel& m) {
  model_ = std::make_unique<model::RobotModel>(m);
  ws_ = std::make_unique<kinematics::KinematicsWorkspace>(*model_);
  ghostWs_ = std::make_unique<kinematics::KinematicsWorkspace>(*model_);
  q_ = model_->homeConfiguration();
  ghostQ_ = q_;
  rebuildScene();
  updatePose();
  resetView();
}

void ArmView::setJointValues(const QVector<double>& q) {
  if (!model_ || q.size() != model_->dof()) return;
  for (int i = 0; i < q.size(); ++i) q_[i] = q[i];
  posePending_ = true;  // put into the scene when the frame is drawn
  render();
}

void ArmView::setObstacles(const QVector<QVector4D>& spheres) {
  obstacles_ = spheres;
  redrawObstacles();
}

void ArmView::setFusedObstacles(const QVector<QVector4D>& spheres) {
  // The cameras report at 15 Hz and their estimates wander by fractions of a millimetre with
  // the noise: a change nobody could see on the screen is not drawn.
  bool same = spheres.size() == fused_.size();
  for (int i = 0; same && i < spheres.size(); ++i)
    same = (spheres[i].toVector3D() - fused_[i].toVector3D()).length() < kUnseenMove &&
           std::abs(spheres[i].w() - fused_[i].w()) < kUnseenMove;
  if (same) return;
  fused_ = spheres;
  redrawObstacles();
}

void ArmView::redrawObstacles() {
  for (auto& a : obstacleActors_) renderer_->RemoveActor(a);
  for (auto& a : fusedActors_) renderer_->RemoveActor(a);
  obstacleActors_.clear();
  fusedActors_.clear();
  addObstacleActors();
  render();
}

void ArmView::setCameraFrusta(const QVector<QVector<QVector3D>>& frusta) {
  if (frusta == frusta_) return;
  frusta_ = frusta;
  for (auto& a : frustumActors_) renderer_->RemoveActor(a);
  frustumActors_.clear();
  addFrustumActors();
  render();
}

void ArmView::addFrustumActors() {
  for (const auto& f : frusta_) {
    if (f.size() != 5) continue;
    auto pts = vtkSmartPointer<vtkPoints>::New();
    for (const QVector3D& p : f) pts->InsertNextPoint(p.x(), p.y(), p.z());
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (vtkIdType k = 1; k <= 4; ++k) {
      const vtkIdType ray[2] = {0, k};
      lines->InsertNextCell(2, ray);
      const vtkIdType edge[2] = {k, k % 4 + 1};
      lines->InsertNextCell(2, edge);
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(pts);
    poly->SetLines(lines);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(poly);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.75, 0.75, 0.8);
    actor->GetProperty()->SetLineWidth(1.5);
    renderer_->AddActor(actor);
    frustumActors_.push_back(actor);
  }
}

void ArmView::addObstacleActors() {
  for (int k = 0; k < obstacles_.size() + fused_.size(); ++k) {
    const bool fused = k >= obstacles_.size();
    const QVector4D& o = fused ? fused_[k - obstacles_.size()] : obstacles_[k];
    auto sphere = vtkSmartPointer<vtkSphereSource>::New();
    sphere->SetCenter(o.x(), o.y(), o.z());
    sphere->SetRadius(o.w());
    sphere->SetThetaResolution(32);
    sphere->SetPhiResolution(24);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(sphere->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    if (fused) actor->GetProperty()->SetColor(1.0, 0.7, 0.1);
    else actor->GetProperty()->SetColor(0.85, 0.15, 0.15);
    actor->GetProperty()->SetOpacity(0.55);
    renderer_->AddActor(actor);
    (fused ? fusedActors_ : obstacleActors_).push_back(actor);
  }
}

void ArmView::rebuildScene() {
  renderer_->RemoveAllViewProps();
  jointActors_.clear();
  overlay_.clear();
  programActors_.clear();  // a program belongs to the robot it was written for
  programPoints_ = 0;
  programPath_ = false;
  plannedActor_ = nullptr;
  obstacleActors_.clear();
  fusedActors_.clear();
  frustumActors_.clear();
  // Size from the arm's extent at home: every frame's distance from the base.
  kinematics::forwardKinematics(*model_, q_, *ws_);
  double reach = 0.2;
  for (const auto& f : ws_->frames) reach = std::max(reach, (f.p - model_->base.p).norm());
  reach = std::max(reach, (ws_->tool.p - model_->base.p).norm());
  scale_ = reach;

  // "Up" is against gravity: z for most arms, y for the planar two-link mechanism.
  up_ = model_->gravity.norm() > 0 ? Eigen::Vector3d(-model_->gravity.normalized()) : Eigen::Vector3d::UnitZ();
  side_ = std::abs(up_.z()) > 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d(up_.cross(Eigen::Vector3d::UnitZ()).normalized());
  const Eigen::Vector3d e2 = up_.cross(side_);
  height_ = (ws_->tool.p - model_->base.p).dot(up_);
  for (const auto& f : ws_->frames) height_ = std::max(height_, (f.p - model_->base.p).dot(up_));
  auto plane = vtkSmartPointer<vtkPlaneSource>::New();
  const double half = 1.2 * reach;
  // Textbook models put frame 0 at the shoulder (the Puma's first two axes meet at the base
  // origin): stand those on a pedestal so the arm does not reach through the floor. Arms
  // whose second axis is above the base (UR, Panda: d1 > 0) stand on the floor.
  double rise = 0;
  for (int i = 0; i < std::min(2, model_->dof()); ++i) rise = std::max(rise, (ws_->axisPoint[i] - model_->base.p).dot(up_));
  pedestal_ = rise < 0.05 * reach ? 0.6 * reach : 0.0;
  const Eigen::Vector3d floorCentre = model_->base.p - pedestal_ * up_;
  const Eigen::Vector3d o = floorCentre - half * side_ - half * e2, p1 = o + 2 * half * side_, p2 = o + 2 * half * e2;
  plane->SetOrigin(o.x(), o.y(), o.z());
  plane->SetPoint1(p1.x(), p1.y(), p1.z());
  plane->SetPoint2(p2.x(), p2.y(), p2.z());
  plane->SetResolution(24, 24);
  auto floorMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  floorMapper->SetInputConnection(plane->GetOutputPort());
  floorActor_ = vtkSmartPointer<vtkActor>::New();
  floorActor_->SetMapper(floorMapper);
  floorActor_->GetProperty()->SetRepresentationToWireframe();
  floorActor_->GetProperty()->SetColor(0.62, 0.66, 0.70);
  floorActor_->GetProperty()->LightingOff();
  renderer_->AddActor(floorActor_);

  // Pedestal: a flat disc under the base frame, or a column from the floor up to it.
  auto disc = vtkSmartPointer<vtkCylinderSource>::New();
  disc->SetRadius((pedestal_ > 0 ? 0.06 : 0.09) * scale_);
  disc->SetHeight(pedestal_ > 0 ? pedestal_ : 0.02 * scale_);
  disc->SetResolution(40);
  auto discMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  discMapper->SetInputConnection(disc->GetOutputPort());
  auto discActor = vtkSmartPointer<vtkActor>::New();
  discActor->SetMapper(discMapper);
  discActor->GetProperty()->SetColor(0.35, 0.37, 0.40);
  const Eigen::Vector3d discCentre = pedestal_ > 0 ? Eigen::Vector3d(model_->base.p - 0.5 * pedestal_ * up_)
                                                   : Eigen::Vector3d(model_->base.p + 0.01 * scale_ * up_);
  discActor->SetUserMatrix(toVtk(cylinderAlong(up_, discCentre)));
  renderer_->AddActor(discActor);

  const int n = model_->dof();
  chainActor_ = makeChainTube(n, 0.022 * scale_, chainPoints_, chain_);
  chainActor_->GetProperty()->SetColor(0.93, 0.55, 0.18);
  chainActor_->GetProperty()->SetSpecular(0.4);
  renderer_->AddActor(chainActor_);

  for (int i = 0; i < n; ++i) {
    auto cyl = vtkSmartPointer<vtkCylinderSource>::New();
    const bool rev = model_->joints[i].revolute();
    cyl->SetRadius((rev ? 0.032 : 0.022) * scale_);
    cyl->SetHeight((rev ? 0.09 : 0.16) * scale_);
    cyl->SetResolution(24);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(cyl->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(rev ? 0.25 : 0.55, rev ? 0.55 : 0.35, rev ? 0.85 : 0.75);
    renderer_->AddActor(actor);
    jointActors_.push_back(actor);
  }
  auto makeAxes = [&](double len) {
    auto a = vtkSmartPointer<vtkAxesActor>::New();
    a->SetTotalLength(len, len, len);
    a->SetShaftTypeToCylinder();
    a->SetCylinderRadius(0.03);
    a->AxisLabelsOff();
    renderer_->AddActor(a);
    return a;
  };
  baseAxes_ = makeAxes(0.25 * scale_);
  toolAxes_ = makeAxes(0.15 * scale_);
  addVisualActors();
  addObstacleActors();
  addFrustumActors();
  addGhostActor();
}

void ArmView::addGhostActor() {
  ghostActor_ = makeChainTube(model_->dof(), 0.026 * scale_, ghostPoints_, ghost_);
  ghostActor_->GetProperty()->SetColor(0.55, 0.8, 1.0);
  ghostActor_->GetProperty()->SetOpacity(0.4);
  ghostActor_->SetVisibility(false);
  ghostLabel_->hide();
  renderer_->AddActor(ghostActor_);
  updateGhost();
}

void ArmView::updateGhost() {
  if (!model_ || !ghostPoints_) return;
  kinematics::forwardKinematics(*model_, ghostQ_, *ghostWs_);
  setChainPoints(*ghostWs_, model_->dof(), ghostPoints_, ghost_);
}

void ArmView::setGhost(const QVector<double>& q) {
  if (!model_ || q.size() != model_->dof()) return;
  for (int i = 0; i < q.size(); ++i) ghostQ_[i] = q[i];
  updateGhost();
  ghostActor_->SetVisibility(true);
  ghostLabel_->setVisible(replayLabel_->isHidden());  // a replay's label says what the ghost is
  render();
}

void ArmView::setReplayBanner(const QString& text) {
  if (text == replayLabel_->text() && replayLabel_->isVisible() == !text.isEmpty()) return;
  replayLabel_->setText(text);
  replayLabel_->setVisible(!text.isEmpty());
  if (!text.isEmpty()) ghostLabel_->hide();
  else if (ghostShown()) ghostLabel_->show();
}

QString ArmView::replayBanner() const { return replayLabel_->isHidden() ? QString() : replayLabel_->text(); }

void ArmView::clearGhost() {
  if (!ghostActor_ || !ghostActor_->GetVisibility()) return;
  ghostActor_->SetVisibility(false);
  ghostLabel_->hide();
  render();
}

bool ArmView::ghostShown() const { return ghostActor_ && ghostActor_->GetVisibility(); }

void ArmView::setStopBanner(const QString& text) {
  if (text == stopLabel_->text() && stopLabel_->isVisible() == !text.isEmpty()) return;
  stopLabel_->setText(text);
  QPalette pal = palette();
  pal.setColor(QPalette::Window, text.isEmpty() ? palette().color(QPalette::Base) : QColor(198, 40, 40));
  setPalette(pal);
  layout()->setContentsMargins(text.isEmpty() ? QMargins() : QMargins(5, 5, 5, 5));
  stopLabel_->setVisible(!text.isEmpty());
}

QString ArmView::stopBanner() const { return stopLabel_->isHidden() ? QString() : stopLabel_->text(); }

void ArmView::addVisualActors() {
  visualActors_.clear();
  for (std::size_t link = 0; link < model_->visuals.size(); ++link) {
    for (const auto& v : model_->visuals[link]) {
      vtkSmartPointer<vtkAlgorithm> src;
      math::Transform local;  // the source's own frame onto the URDF shape's
      Eigen::Vector3d scale = Eigen::Vector3d::Ones();
      switch (v.shape) {
        case model::LinkVisual::Shape::Mesh: {
          if (!v.geometry) continue;  // the import named it in the notes
          auto points = vtkSmartPointer<vtkPoints>::New();
          points->SetNumberOfPoints(static_cast<vtkIdType>(v.geometry->vertices.size()));
          for (std::size_t i = 0; i < v.geometry->vertices.size(); ++i) {
            const auto& p = v.geometry->vertices[i];
            points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
          }
          auto cells = vtkSmartPointer<vtkCellArray>::New();
          for (const auto& t : v.geometry->triangles) {
            const vtkIdType ids[3] = {t[0], t[1], t[2]};
            cells->InsertNextCell(3, ids);
          }
          auto poly = vtkSmartPointer<vtkPolyData>::New();
          poly->SetPoints(points);
          poly->SetPolys(cells);
          auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();  // smooth shading of faceted files
          normals->SetInputData(poly);
          normals->SetFeatureAngle(40);
          src = normals;
          scale = v.scale;
          break;
        }
        case model::LinkVisual::Shape::Box: {
          auto c = vtkSmartPointer<vtkCubeSource>::New();
          c->SetXLength(v.size.x());
          c->SetYLength(v.size.y());
          c->SetZLength(v.size.z());
          src = c;
          break;
        }
        case model::LinkVisual::Shape::Cylinder: {  // URDF's along z, VTK's along y
          auto c = vtkSmartPointer<vtkCylinderSource>::New();
          c->SetRadius(v.size.x());
          c->SetHeight(v.size.y());
          c->SetResolution(32);
          src = c;
          local = cylinderAlong(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
          break;
        }
        case model::LinkVisual::Shape::Sphere: {
          auto c = vtkSmartPointer<vtkSphereSource>::New();
          c->SetRadius(v.size.x());
          c->SetThetaResolution(24);
          c->SetPhiResolution(16);
          src = c;
          break;
        }
      }
      auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
      mapper->SetInputConnection(src->GetOutputPort());
      auto actor = vtkSmartPointer<vtkActor>::New();
      actor->SetMapper(mapper);
      actor->GetProperty()->SetColor(v.rgba[0], v.rgba[1], v.rgba[2]);
      actor->GetProperty()->SetOpacity(v.rgba[3]);
      actor->GetProperty()->SetSpecular(0.3);
      renderer_->AddActor(actor);
      visualActors_.push_back({actor, static_cast<int>(link), v.origin * local, scale});
    }
  }
  // A robot that brings its own look is drawn with it, not as a stick figure - unless a
  // moving link has nothing to show (a mesh that could not be read).
  bool sticks = visualActors_.empty();
  for (std::size_t link = 1; link < model_->visuals.size(); ++link) {
    bool drawn = false;
    for (const auto& v : model_->visuals[link]) drawn = drawn || v.shape != model::LinkVisual::Shape::Mesh || v.geometry;
    sticks = sticks || !drawn;
  }
  chainActor_->SetVisibility(sticks);
  for (auto& a : jointActors_) a->SetVisibility(sticks);
}

bool ArmView::stickFigureShown() const { return chainActor_ && chainActor_->GetVisibility(); }

void ArmView::updatePose() {
  posePending_ = false;
  if (!model_) return;
  kinematics::forwardKinematics(*model_, q_, *ws_);
  const int n = model_->dof();
  setChainPoints(*ws_, n, chainPoints_, chain_);
  for (int i = 0; i < n; ++i) jointActors_[i]->SetUserMatrix(toVtk(cylinderAlong(ws_->axisDir[i], ws_->axisPoint[i])));
  baseAxes_->SetUserMatrix(toVtk(ws_->frames[0]));
  toolAxes_->SetUserMatrix(toVtk(ws_->tool));
  for (auto& va : visualActors_) {
    auto M = toVtk(ws_->frames[static_cast<std::size_t>(va.link)] * va.origin);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M->SetElement(r, c, M->GetElement(r, c) * va.scale[c]);
    va.actor->SetUserMatrix(M);
  }
}

void ArmView::setTrajectoryOverlay(std::shared_ptr<const trajectory::StudyResult> study) {
  for (auto& a : overlay_) renderer_->RemoveActor(a);
  overlay_.clear();
  if (study) {
    auto add = [&](vtkSmartPointer<vtkActor> actor) {
      renderer_->AddActor(actor);
      overlay_.push_back(actor);
    };
    if (!study->entries.empty()) add(polylineActor(study->entries.front().sampled.xRef, 1.0, 1.0, 1.0, 3.0f));
    for (const auto& e : study->entries) {
      const QColor c = methodColor(e.method);
      add(polylineActor(e.sampled.x, c.redF(), c.greenF(), c.blueF(), 2.0f));
    }
    for (const auto& x : study->knots.x) add(markerActor(x, 0.008 * scale_, 1.0, 1.0, 0.3));
  }
  render();
}

void ArmView::setProgramOverlay(const std::vector<Eigen::Vector3d>& path,
                                const std::vector<std::pair<QString, Eigen::Vector3d>>& points) {
  for (auto& a : programActors_) renderer_->RemoveViewProp(a);
  programActors_.clear();
  programPoints_ = 0;
  programPath_ = path.size() >= 2;
  if (programPath_) {
    auto actor = polylineActor(path, 0.2, 0.9, 1.0, 2.5f);
    renderer_->AddActor(actor);
    programActors_.push_back(actor);
  }
  for (const auto& [name, x] : points) {
    auto actor = markerActor(x, 0.006 * scale_, 1.0, 0.4, 0.9);
    renderer_->AddActor(actor);
    programActors_.push_back(actor);
    auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    label->SetInput(name.toUtf8().constData());
    label->SetPosition(x.x(), x.y(), x.z() + 0.02 * scale_);
    label->GetTextProperty()->SetFontSize(14);
    label->GetTextProperty()->SetColor(1.0, 0.75, 0.95);
    label->GetTextProperty()->SetJustificationToCentered();
    renderer_->AddViewProp(label);
    programActors_.push_back(label);
    ++programPoints_;
  }
  render();
}

void ArmView::setPlannedPath(const std::vector<Eigen::Vector3d>& path) {
  if (plannedActor_) renderer_->RemoveViewProp(plannedActor_);
  plannedActor_ = nullptr;
  if (path.size() >= 2) {
    plannedActor_ = polylineActor(path, 1.0, 0.25, 0.85, 4.0f);
    renderer_->AddActor(plannedActor_);
  }
  render();
}

void ArmView::resetView() {
  if (!model_) return;
  vtkCamera* cam = renderer_->GetActiveCamera();
  const Eigen::Vector3d e2 = up_.cross(side_);
  // An arm that stands straight up in its first pose (a zero pose of a URDF) is framed whole.
  const double tall = std::max(1.0, height_ / (0.8 * scale_));
  const Eigen::Vector3d focal = model_->base.p + (0.45 * scale_ * tall - 0.5 * pedestal_) * up_;
  const Eigen::Vector3d eye = focal + scale_ * tall * (1.35 * side_ - 1.75 * e2 + 0.85 * up_);
  cam->SetFocalPoint(focal.x(), focal.y(), focal.z());
  cam->SetPosition(eye.x(), eye.y(), eye.z());
  cam->SetViewUp(up_.x(), up_.y(), up_.z());
  renderer_->ResetCameraClippingRange();
  render();
}

void ArmView::render() {
  if (renderQueued_) return;
  renderQueued_ = true;
  const int minMs = minFrameMs();
  const qint64 since = lastFrame_.isValid() ? lastFrame_.elapsed() : minMs;
  QTimer::singleShot(since >= minMs ? 0 : static_cast<int>(minMs - since), this, [this] {
    if (!renderQueued_) return;
    // A software renderer spends two thirds of a frame on the smoothing pass: frames in a
    // stream go without it, and the one that stays on screen gets it.
    if (softwareGl_ == 1) {
      renderer_->UseFXAAOff();
      settle_.start();
    }
    renderNow();
  });
}

bool ArmView::smoothed() const { return renderer_->GetUseFXAA(); }

int ArmView::minFrameMs() const { return softwareGl_ == 1 ? kMinFrameMsSoftware : kMinFrameMs; }

void ArmView::renderNow() {
  renderQueued_ = false;
  lastFrame_.start();
  ++frames_;
  if (posePending_) updatePose();
  if (window_) window_->Render();
  QVTKOpenGLWindow* gl = vtk_->embeddedOpenGLWindow();
  gl->update();
  if (softwareGl_ < 0 && gl->isValid() && gl->context()) {
    gl->makeCurrent();
    const auto* name = reinterpret_cast<const char*>(gl->context()->functions()->glGetString(GL_RENDERER));
    const QString renderer = QString::fromLatin1(name ? name : "");
    softwareGl_ = renderer.contains(QLatin1String("llvmpipe"), Qt::CaseInsensitive) ||
                  renderer.contains(QLatin1String("softpipe"), Qt::CaseInsensitive) ||
                  renderer.contains(QLatin1String("swrast"), Qt::CaseInsensitive);
    emit frameRateKnown(1000.0 / minFrameMs());
  }
}

QImage ArmView::grabView() {
  renderNow();
  QCoreApplication::processEvents();
  // What the screen shows of the native window: its framebuffer, read back after the swap,
  // is not always kept (a first window with --panel came out empty). The framebuffer when
  // the window is not on screen.
  QVTKOpenGLWindow* gl = vtk_->embeddedOpenGLWindow();
  QImage view;
  if (gl->isExposed())
    if (QScreen* screen = gl->screen()) view = screen->grabWindow(gl->winId()).toImage();
  if (view.isNull() || view.size() != vtk_->size() * gl->devicePixelRatio()) view = vtk_->grabFramebuffer();
  return view;
}

bool ArmView::viewReady() const {
  const QVTKOpenGLWindow* gl = vtk_->embeddedOpenGLWindow();
  return gl && gl->isExposed() && gl->isValid() && frames_ > 0;
}

QImage ArmView::grabWithView(QWidget* top) {
  QImage shot = top->grab().toImage();
  if (!vtk_->isVisible() || !top->isAncestorOf(vtk_)) return shot;
  const QImage view = grabView();
  QPainter p(&shot);
  p.drawImage(QRect(vtk_->mapTo(top, QPoint(0, 0)), vtk_->size()), view);
  return shot;
}

}  // namespace wb::widgets
