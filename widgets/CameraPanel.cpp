// SPDX-License-Identifier: Apache-2.0
#include "CameraPanel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include "Units.hpp"

namespace wb::widgets {

/// One camera's picture, overlays composed at the image's own resolution, drawn scaled.
class CameraImage : public QWidget {
 public:
  explicit CameraImage(QWidget* parent = nullptr) : QWidget(parent) {
    setMinimumSize(120, 90);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  }
  void setComposed(const QImage& img) {
    composed_ = img;
    update();
  }
  const QImage& composed() const { return composed_; }
  // Small: the dock sizes its panel to the preferred height, and the views then grow into
  // whatever room there is.
  QSize sizeHint() const override { return {160, 90}; }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.fillRect(rect(), QColor(30, 30, 30));
    if (composed_.isNull()) {
      p.setPen(Qt::lightGray);
      p.drawText(rect(), Qt::AlignCenter, tr("no frame"));
      return;
    }
    const QSize s = composed_.size().scaled(size(), Qt::KeepAspectRatio);
    const QRect target(QPoint((width() - s.width()) / 2, (height() - s.height()) / 2), s);
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    p.drawImage(target, composed_);
  }

 private:
  QImage composed_;
};

namespace {
/// A table that asks for little room: a few rows show in a short dock, more when it is tall.
class CompactTable : public QTableWidget {
 public:
  using QTableWidget::QTableWidget;
  QSize sizeHint() const override { return {240, 70}; }
};

/// Tint where a Grayscale8 mask is set.
void tint(QImage& img, const QImage& mask, QColor c) {
  if (mask.isNull() || mask.size() != img.size()) return;
  QImage layer(img.size(), QImage::Format_ARGB32_Premultiplied);
  layer.fill(Qt::transparent);
  const QRgb colour = qPremultiply(qRgba(c.red(), c.green(), c.blue(), c.alpha()));
  for (int y = 0; y < mask.height(); ++y) {
    const uchar* m = mask.constScanLine(y);
    auto* out = reinterpret_cast<QRgb*>(layer.scanLine(y));
    for (int x = 0; x < mask.width(); ++x)
      if (m[x] > 40) out[x] = colour;
  }
  QPainter p(&img);
  p.drawImage(0, 0, layer);
}
}  // namespace

CameraPanel::CameraPanel(QWidget* parent) : QWidget(parent) {
  // The views on the left, what they give and how they are set up in tabs on the right: the
  // dock under the 3D view is short (about 170 px on a 1366x768 screen), and everything must
  // be there without scrolling.
  auto* root = new QHBoxLayout(this);
  root->setContentsMargins(4, 2, 4, 2);
  auto* left = new QVBoxLayout;
  auto* viewsRow = new QHBoxLayout;
  for (int i = 0; i < 3; ++i) {
    auto* col = new QVBoxLayout;
    auto* img = new CameraImage;
    img->setObjectName(QStringLiteral("cameraImage%1").arg(i));
    auto* stats = new QLabel(tr("-"));
    stats->setObjectName(QStringLiteral("cameraStats%1").arg(i));
    stats->setWordWrap(true);
    stats->setStyleSheet(QStringLiteral("font-size: 8pt"));
    col->addWidget(img, 1);
    col->addWidget(stats);
    viewsRow->addLayout(col, 1);
    images_.push_back(img);
    statLabels_.push_back(stats);
  }
  left->addLayout(viewsRow, 1);
  status_ = new QLabel;
  status_->setObjectName(QStringLiteral("cameraStatus"));
  status_->setWordWrap(true);
  status_->hide();  // until there is something to say
  left->addWidget(status_);
  root->addLayout(left, 3);

  auto* tabs = new QTabWidget;
  tabs->setObjectName(QStringLiteral("cameraTabs"));
  tabs->setDocumentMode(true);

  auto* fuPage = new QWidget;
  auto* fu = new QVBoxLayout(fuPage);
  fu->setContentsMargins(0, 2, 0, 0);
  fusedTable_ = new CompactTable(0, 6);
  fusedTable_->setObjectName(QStringLiteral("fusedTable"));
  fusedTable_->setHorizontalHeaderLabels({tr("x [mm]"), tr("y [mm]"), tr("z [mm]"), tr("r [mm]"), tr("cams"), tr("resid. [px]")});
  fusedTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  for (int c : {4, 5}) fusedTable_->horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
  fusedTable_->verticalHeader()->hide();
  fusedTable_->verticalHeader()->setDefaultSectionSize(fusedTable_->fontMetrics().height() + 6);
  fusedTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  fusedTable_->setMinimumHeight(60);
  fu->addWidget(fusedTable_, 1);
  fusionStats_ = new QLabel(tr("fusion: not running"));
  fusionStats_->setObjectName(QStringLiteral("fusionStats"));
  fusionStats_->setWordWrap(true);
  fusionStats_->setStyleSheet(QStringLiteral("font-size: 8pt"));
  fu->addWidget(fusionStats_);
  tabs->addTab(fuPage, tr("Fused obstacles"));
  tabs->setTabToolTip(0, tr("The obstacles the cameras give the NMPC"));

  auto* srcPage = new QWidget;
  auto* srcLayout = new QVBoxLayout(srcPage);
  srcLayout->setContentsMargins(0, 2, 0, 0);
  sourceGrid_ = new QWidget;
  new QGridLayout(sourceGrid_);
  sourceGrid_->layout()->setContentsMargins(0, 0, 0, 0);
  static_cast<QGridLayout*>(sourceGrid_->layout())->setVerticalSpacing(2);
  srcLayout->addWidget(sourceGrid_);
  auto* buttons = new QHBoxLayout;
  restart_ = new QPushButton(tr("Apply && restart"));
  restart_->setObjectName(QStringLiteral("cameraRestart"));
  restart_->setToolTip(tr("Restart every camera with the sources and modes above"));
  background_ = new QPushButton(tr("Capture background"));
  background_->setObjectName(QStringLiteral("cameraBackground"));
  background_->setToolTip(tr("The cell is empty now: the next frame of each camera becomes its background"));
  buttons->addWidget(restart_);
  buttons->addWidget(background_);
  srcLayout->addLayout(buttons);
  srcLayout->addStretch(1);
  tabs->addTab(srcPage, tr("Sources"));

  auto* ovPage = new QWidget;
  auto* ov = new QGridLayout(ovPage);
  ov->setContentsMargins(0, 2, 0, 0);
  ov->setVerticalSpacing(2);
  int placed = 0;
  auto check = [&](const QString& text, const char* name, bool on) {
    auto* b = new QCheckBox(text);
    b->setObjectName(QString::fromLatin1(name));
    b->setChecked(on);
    ov->addWidget(b, placed / 3, placed % 3);
    ++placed;
    connect(b, &QCheckBox::toggled, this, &CameraPanel::refreshOverlays);
    return b;
  };
  objects_ = check(tr("objects"), "overlayObjects", true);
  mask_ = check(tr("robot mask"), "overlayMask", true);
  change_ = check(tr("change"), "overlayChange", false);
  edges_ = check(tr("edges"), "overlayEdges", false);
  corners_ = check(tr("corners"), "overlayCorners", false);
  fusedBox_ = check(tr("fused"), "overlayFused", true);
  // Spheres placed in the synthetic cell, under the overlays that show them.
  auto* ob = new QHBoxLayout;
  ob->addWidget(new QLabel(tr("Spheres [m]:")));
  obstacles_ = new QLineEdit(QStringLiteral("0.35, 0.25, 0.06, 0.05"));
  obstacles_->setObjectName(QStringLiteral("syntheticObstacles"));
  obstacles_->setToolTip(tr("Spheres placed in the synthetic cell: x, y, z, r [m]; x, y, z, r; ... in the base frame; "
                            "the table top is at z = 0"));
  auto* apply = new QPushButton(tr("Place"));
  apply->setObjectName(QStringLiteral("syntheticPlace"));
  apply->setToolTip(obstacles_->toolTip());
  ob->addWidget(obstacles_, 1);
  ob->addWidget(apply);
  ov->addLayout(ob, 2, 0, 1, 3);
  connect(apply, &QPushButton::clicked, this, &CameraPanel::applyObstacles);
  connect(obstacles_, &QLineEdit::returnPressed, this, &CameraPanel::applyObstacles);

  ov->setRowStretch(3, 1);
  tabs->addTab(ovPage, tr("Overlays"));
  tabs->setTabToolTip(2, tr("What is drawn over the camera views, and the spheres placed in the synthetic cell"));
  root->addWidget(tabs, 2);

  connect(restart_, &QPushButton::clicked, this, [this] { emit restartRequested(choices()); });
  connect(background_, &QPushButton::clicked, this, &CameraPanel::backgroundRequested);
}

void CameraPanel::setSourceKinds(const QStringList& kinds, const QMap<QString, QStringList>& locations) {
  kinds_ = kinds;
  locations_ = locations;
  for (auto* b : kindBoxes_) {
    const QString cur = b->currentText();
    const QSignalBlocker block(b);
    b->clear();
    b->addItems(kinds_);
    b->setCurrentText(cur);
  }
}

void CameraPanel::setCameras(const QStringList& names, const QVector<CameraChoice>& current) {
  auto* grid = static_cast<QGridLayout*>(sourceGrid_->layout());
  while (QLayoutItem* it = grid->takeAt(0)) {
    delete it->widget();
    delete it;
  }
  kindBoxes_.clear();
  modeBoxes_.clear();
  locationEdits_.clear();
  nameLabels_.clear();
  for (int i = 0; i < names.size(); ++i) {
    auto* name = new QLabel(names[i]);
    auto* kind = new QComboBox;
    kind->setObjectName(QStringLiteral("cameraKind%1").arg(i));
    kind->addItems(kinds_);
    auto* loc = new QLineEdit;
    loc->setObjectName(QStringLiteral("cameraLocation%1").arg(i));
    loc->setPlaceholderText(tr("device or file"));
    loc->setToolTip(tr("v4l2: /dev/videoN; file: a video or an image folder; synthetic: not used"));
    auto* mode = new QComboBox;
    mode->setObjectName(QStringLiteral("cameraMode%1").arg(i));
    mode->addItems({QStringLiteral("320x240@50"), QStringLiteral("160x120@100")});
    mode->setEditable(true);
    mode->setToolTip(tr("WxH@fps; the thesis's modes are 320x240 @ 50 fps and 160x120 @ 100 fps"));
    if (i < current.size()) {
      kind->setCurrentText(current[i].kind);
      loc->setText(current[i].location);
      mode->setCurrentText(current[i].mode);
    }
    connect(kind, &QComboBox::currentTextChanged, this, [this, loc](const QString& k) {
      const QStringList l = locations_.value(k);
      if (!l.isEmpty() && loc->text().isEmpty()) loc->setText(l.first());
      loc->setEnabled(k != QLatin1String("synthetic"));
    });
    loc->setEnabled(kind->currentText() != QLatin1String("synthetic"));
    grid->addWidget(name, i, 0);
    grid->addWidget(kind, i, 1);
    grid->addWidget(loc, i, 2);
    grid->addWidget(mode, i, 3);
    grid->setColumnStretch(2, 1);
    kindBoxes_.push_back(kind);
    locationEdits_.push_back(loc);
    modeBoxes_.push_back(mode);
    nameLabels_.push_back(name);
  }
}

QVector<CameraChoice> CameraPanel::choices() const {
  QVector<CameraChoice> out;
  for (int i = 0; i < kindBoxes_.size(); ++i)
    out.push_back({kindBoxes_[i]->currentText(), locationEdits_[i]->text().trimmed(), modeBoxes_[i]->currentText().trimmed()});
  return out;
}

bool CameraPanel::showObjects() const { return objects_->isChecked(); }
bool CameraPanel::showMask() const { return mask_->isChecked(); }
bool CameraPanel::showEdges() const { return edges_->isChecked(); }
bool CameraPanel::showCorners() const { return corners_->isChecked(); }
bool CameraPanel::showChange() const { return change_->isChecked(); }

QImage CameraPanel::renderedView(int i) const { return i >= 0 && i < images_.size() ? images_[i]->composed() : QImage(); }

void CameraPanel::refreshOverlays() {
  emit overlaysChanged(edges_->isChecked(), corners_->isChecked());
  setViews(views_);
}

void CameraPanel::setViews(const QVector<CameraViewData>& views) {
  views_ = views;
  for (int i = 0; i < images_.size(); ++i) {
    if (i >= views.size()) {
      images_[i]->setComposed(QImage());
      statLabels_[i]->setText(QString());
      continue;
    }
    const CameraViewData& v = views[i];
    QImage img = v.image.convertToFormat(QImage::Format_ARGB32_Premultiplied);
    if (!img.isNull()) {
      if (edges_->isChecked()) tint(img, v.edges, QColor(60, 255, 60, 150));
      if (mask_->isChecked()) tint(img, v.armMask, QColor(40, 90, 255, 90));
      if (change_->isChecked()) tint(img, v.change, QColor(255, 0, 255, 130));
      QPainter p(&img);
      p.setRenderHint(QPainter::Antialiasing);
      if (corners_->isChecked()) {
        p.setPen(QPen(QColor(0, 230, 255), 1));
        for (const QPointF& c : v.corners) p.drawEllipse(c, 1.5, 1.5);
      }
      if (objects_->isChecked()) {
        p.setPen(QPen(QColor(255, 235, 0), 2));
        for (const QRectF& b : v.boxes) p.drawRect(b);
        p.setPen(QPen(QColor(255, 40, 40), 1.5));
        for (const QPointF& c : v.centroids) {
          p.drawLine(c + QPointF(-4, 0), c + QPointF(4, 0));
          p.drawLine(c + QPointF(0, -4), c + QPointF(0, 4));
        }
      }
      if (fusedBox_->isChecked()) {
        p.setPen(QPen(Qt::white, 1.2, Qt::DashLine));
        for (const QPointF& c : v.fused) p.drawEllipse(c, 7, 7);
      }
      p.setPen(Qt::white);
      p.drawText(QPointF(4, 12), v.name);
    }
    images_[i]->setComposed(img);
    QString stages;
    for (const auto& s : v.stageMs) stages += QStringLiteral(" %1 %2").arg(s.first).arg(s.second, 0, 'f', 2);
    QString text = tr("%1 fps, %2 ms/frame, %3 objects, %4 dropped")
                       .arg(v.fps, 0, 'f', 1)
                       .arg(v.processMs, 0, 'f', 2)
                       .arg(v.boxes.size())
                       .arg(v.dropped);
    // The stages in the tooltip: a line of them does not fit under a view in a short dock.
    statLabels_[i]->setToolTip(tr("%1\nstages [ms]:%2").arg(v.source, stages));
    if (!v.error.isEmpty()) text += QStringLiteral("\n") + v.error;
    statLabels_[i]->setText(text);
    statLabels_[i]->setStyleSheet(v.error.isEmpty() ? QStringLiteral("font-size: 8pt")
                                                    : QStringLiteral("font-size: 8pt; color: #c62828"));
  }
}

void CameraPanel::setFused(const QVector<FusedObstacleData>& fused, const QString& fusionStats) {
  fused_ = fused;
  fusedTable_->setRowCount(fused.size());
  for (int r = 0; r < fused.size(); ++r) {
    const auto& f = fused[r];
    const double vals[4] = {f.sphere.x(), f.sphere.y(), f.sphere.z(), f.sphere.w()};
    for (int c = 0; c < 4; ++c) fusedTable_->setItem(r, c, new QTableWidgetItem(fixed(vals[c] * 1e3, 1)));  // m -> mm
    fusedTable_->setItem(r, 4, new QTableWidgetItem(f.stale ? tr("%1 (stale)").arg(f.cameras) : QString::number(f.cameras)));
    fusedTable_->setItem(r, 5, new QTableWidgetItem(fixed(f.residualPx, 2)));
  }
  fusionStats_->setText(fusionStats);
}

void CameraPanel::setStatus(const QString& text, bool error) {
  status_->setText(text);
  status_->setVisible(!text.isEmpty());
  status_->setStyleSheet(error ? QStringLiteral("color: #c62828") : QString());
}

bool CameraPanel::parseSpheres(const QString& text, QVector<QVector4D>& out, QString& error) {
  QVector<QVector4D> s;
  const QStringList entries = text.split(QLatin1Char(';'), Qt::SkipEmptyParts);
  for (int i = 0; i < entries.size(); ++i) {
    const QStringList f = entries[i].split(QLatin1Char(','));
    if (f.size() != 4) {
      error = tr("obstacle %1: want x, y, z, r (4 numbers), got %2").arg(i + 1).arg(f.size());
      return false;
    }
    double v[4];
    for (int k = 0; k < 4; ++k) {
      bool ok = false;
      v[k] = f[k].trimmed().toDouble(&ok);
      if (!ok || !std::isfinite(v[k])) {
        error = tr("obstacle %1: '%2' is not a number").arg(i + 1).arg(f[k].trimmed());
        return false;
      }
    }
    if (!(v[3] > 0.005 && v[3] < 0.5)) {
      error = tr("obstacle %1: the radius %2 m is not between 0.005 and 0.5 m").arg(i + 1).arg(v[3]);
      return false;
    }
    s.push_back(QVector4D(float(v[0]), float(v[1]), float(v[2]), float(v[3])));
  }
  out = s;
  return true;
}

QString CameraPanel::sphereText(const QVector<QVector4D>& spheres) {
  QStringList parts;
  for (const auto& v : spheres)
    parts << QStringLiteral("%1, %2, %3, %4").arg(v.x()).arg(v.y()).arg(v.z()).arg(v.w());
  return parts.join(QStringLiteral("; "));
}

bool CameraPanel::placeObstacles(const QVector<QVector4D>& spheres) {
  obstacles_->setText(sphereText(spheres));
  QVector<QVector4D> check;
  QString error;
  const bool ok = parseSpheres(obstacles_->text(), check, error);
  applyObstacles();
  return ok;
}

void CameraPanel::applyObstacles() {
  QVector<QVector4D> s;
  QString error;
  if (!parseSpheres(obstacles_->text(), s, error)) {
    setStatus(tr("Obstacles not placed: %1").arg(error), true);
    return;
  }
  setStatus(tr("%1 obstacle(s) placed in the synthetic cell").arg(s.size()), false);
  emit syntheticObstaclesChanged(s);
}

}  // namespace wb::widgets
