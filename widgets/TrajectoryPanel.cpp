// SPDX-License-Identifier: Apache-2.0
#include "TrajectoryPanel.hpp"

#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>

#include "MethodStyle.hpp"

namespace wb::widgets {
namespace {
const char* kAxes[3] = {"x", "y", "z"};
}

TrajectoryPanel::TrajectoryPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  form_ = new QFormLayout;
  outer->addLayout(form_);
  preset_ = new QComboBox(this);
  preset_->setObjectName(QStringLiteral("presetBox"));
  form_->addRow(tr("Preset"), preset_);
  type_ = new QComboBox(this);
  type_->addItems({QStringLiteral("line"), QStringLiteral("helix"), QStringLiteral("ellipse")});
  form_->addRow(tr("Path"), type_);
  for (const char* vec : {"start", "end", "centre", "u", "v"})
    for (int k = 0; k < 3; ++k) {
      const bool dir = vec[1] == '\0';  // u and v: directions, no unit
      addField(form_, QStringLiteral("%1.%2").arg(vec, kAxes[k]), QStringLiteral("%1 %2").arg(vec, kAxes[k]), -5, 5, 0.01,
               dir ? QString() : QStringLiteral(" m"));
    }
  addField(form_, QStringLiteral("a"), tr("a (radius / semi-axis)"), 0, 5, 0.01, QStringLiteral(" m"));
  addField(form_, QStringLiteral("b"), tr("b (radius / semi-axis)"), 0, 5, 0.01, QStringLiteral(" m"));
  addField(form_, QStringLiteral("pitch"), tr("pitch (rise per turn)"), -5, 5, 0.01, QStringLiteral(" m"));
  addField(form_, QStringLiteral("duration"), tr("duration Tk"), -100, 100, 0.1, QStringLiteral(" s"));
  knots_ = new QSpinBox(this);
  knots_->setRange(1, 200);  // 1 is refused with a message, as any bad value
  knots_->setValue(11);
  form_->addRow(tr("Knots"), knots_);
  placement_ = new QComboBox(this);
  placement_->addItems({QStringLiteral("time"), QStringLiteral("curvature")});
  form_->addRow(tr("Knot placement"), placement_);
  auto* methodRow = new QGridLayout;  // three a row: the dock stays narrow
  int methodIndex = 0;
  for (trajectory::Method m : trajectory::allMethods()) {
    auto* box = new QCheckBox(QString::fromLatin1(trajectory::methodName(m)), this);
    box->setChecked(true);
    box->setStyleSheet(QStringLiteral("color: %1").arg(methodColor(m).name()));
    methodRow->addWidget(box, methodIndex / 3, methodIndex % 3);
    ++methodIndex;
    methods_.insert(static_cast<int>(m), box);
    connect(box, &QCheckBox::toggled, this, &TrajectoryPanel::recompute);
  }
  form_->addRow(tr("Methods"), methodRow);
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  message_->setObjectName(QStringLiteral("trajectoryMessage"));
  outer->addWidget(message_);

  auto* anim = new QHBoxLayout;
  animMethod_ = new QComboBox(this);
  for (trajectory::Method m : trajectory::allMethods()) animMethod_->addItem(QString::fromLatin1(trajectory::methodName(m)));
  animMethod_->setCurrentIndex(3);
  play_ = new QPushButton(tr("Play"), this);
  play_->setCheckable(true);
  play_->setObjectName(QStringLiteral("play"));
  play_->setToolTip(tr("Preview: a translucent arm plays the path once; the real arm does not move"));
  scrub_ = new QSlider(Qt::Horizontal, this);
  scrub_->setRange(0, 1000);
  speed_ = new QDoubleSpinBox(this);
  speed_->setRange(0.05, 10);
  speed_->setValue(0.25);
  speed_->setSuffix(QStringLiteral(" ×"));
  speed_->setToolTip(tr("Playback speed relative to real time"));
  anim->addWidget(animMethod_);
  anim->addWidget(play_);
  anim->addWidget(scrub_, 1);
  anim->addWidget(speed_);
  outer->addLayout(anim);
  outer->addStretch(1);

  connect(type_, &QComboBox::currentTextChanged, this, [this](const QString& t) {
    showFieldsFor(t);
    recompute();
  });
  connect(preset_, qOverload<int>(&QComboBox::activated), this, &TrajectoryPanel::applyPreset);
  connect(knots_, qOverload<int>(&QSpinBox::valueChanged), this, &TrajectoryPanel::recompute);
  connect(placement_, &QComboBox::currentTextChanged, this, &TrajectoryPanel::recompute);
  connect(play_, &QPushButton::toggled, this, &TrajectoryPanel::setPlaying);
  connect(scrub_, &QSlider::valueChanged, this, [this](int v) {
    if (!study_) return;
    animTime_ = study_->path->duration() * v / 1000.0;
    showFrame(animTime_);
  });
  timer_.setInterval(30);
  connect(&timer_, &QTimer::timeout, this, [this] {
    if (!study_) return;
    animTime_ += 0.030 * speed_->value();
    const bool end = animTime_ >= study_->path->duration();
    if (end) animTime_ = study_->path->duration();
    {
      const QSignalBlocker block(scrub_);
      scrub_->setValue(static_cast<int>(1000 * animTime_ / study_->path->duration()));
    }
    showFrame(animTime_);
    if (end) {
      play_->setChecked(false);  // once through, then it rests at the end
      emit playbackEnded();
    }
  });
  showFieldsFor(QStringLiteral("line"));
}

QDoubleSpinBox* TrajectoryPanel::addField(QFormLayout* form, const QString& key, const QString& label, double lo, double hi,
                                          double step, const QString& unit) {
  auto* s = new QDoubleSpinBox(this);
  s->setRange(lo, hi);
  s->setDecimals(3);
  s->setSingleStep(step);
  s->setSuffix(unit);
  s->setKeyboardTracking(false);
  s->setObjectName(QStringLiteral("field_") + key);
  form->addRow(label, s);
  fields_.insert(key, s);
  rows_.insert(key, s);
  connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &TrajectoryPanel::recompute);
  return s;
}

void TrajectoryPanel::showFieldsFor(const QString& type) {
  for (auto it = rows_.begin(); it != rows_.end(); ++it) {
    const QString key = it.key();
    const QString vec = key.section(QLatin1Char('.'), 0, 0);
    bool show = key == QLatin1String("duration");
    if (type == QLatin1String("line")) show |= vec == QLatin1String("start") || vec == QLatin1String("end");
    if (type == QLatin1String("helix"))
      show |= vec == QLatin1String("centre") || key == QLatin1String("a") || key == QLatin1String("b") ||
              key == QLatin1String("pitch");
    if (type == QLatin1String("ellipse"))
      show |= vec == QLatin1String("centre") || vec == QLatin1String("u") || vec == QLatin1String("v") ||
              key == QLatin1String("a") || key == QLatin1String("b");
    it.value()->setVisible(show);
    if (QWidget* label = form_->labelForField(it.value())) label->setVisible(show);
  }
}

void TrajectoryPanel::setRobot(const model::RobotModel& m) {
  robot_ = std::make_unique<model::RobotModel>(m);
  study_.reset();
  const QSignalBlocker block(preset_);
  preset_->clear();
  for (const auto& name : trajectory::listPresets()) {
    const QString n = QString::fromStdString(name);
    if (n.startsWith(QString::fromStdString(m.name) + QLatin1Char('-'))) preset_->addItem(n.section(QLatin1Char('-'), 1), n);
  }
  if (preset_->count() > 0) applyPreset(0);
  else recompute();
}

void TrajectoryPanel::showSpec(const trajectory::PathSpec& spec, int knots, const QString& placement) {
  loading_ = true;  // one recompute when all is set, not one per field
  const QSignalBlocker b1(type_), b2(knots_), b3(placement_);
  type_->setCurrentText(QString::fromStdString(spec.type));
  showFieldsFor(type_->currentText());
  auto set3 = [&](const char* vec, const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) {
      QDoubleSpinBox* f = fields_.value(QStringLiteral("%1.%2").arg(vec, kAxes[k]));
      const QSignalBlocker b(f);
      f->setValue(v[k]);
    }
  };
  set3("start", spec.start), set3("end", spec.end), set3("centre", spec.centre);
  set3("u", spec.u), set3("v", spec.v);
  for (auto [key, val] : {std::pair<const char*, double>{"a", spec.a},
                          {"b", spec.b},
                          {"pitch", spec.pitch},
                          {"duration", spec.duration}}) {
    QDoubleSpinBox* f = fields_.value(QString::fromLatin1(key));
    const QSignalBlocker b(f);
    f->setValue(val);
  }
  knots_->setValue(knots);
  placement_->setCurrentText(placement);
  loading_ = false;
}

void TrajectoryPanel::applyPreset(int index) {
  if (!robot_ || index < 0) return;
  try {
    const trajectory::Preset p = trajectory::loadPreset(preset_->itemData(index).toString().toStdString(), robot_->name);
    showSpec(p.path, p.knots, QString::fromLatin1(trajectory::placementName(p.placement)));
    recompute();
  } catch (const std::exception& e) {
    loading_ = false;
    message_->setText(
        tr("<span style='color:#c00'>Preset not loaded: %1</span>").arg(QString::fromStdString(e.what()).toHtmlEscaped()));
  }
}

session::TrajectorySetup TrajectoryPanel::setup() const {
  session::TrajectorySetup s;
  s.path = spec();
  s.knots = knots_->value();
  s.placement = placement_->currentText().toStdString();
  for (trajectory::Method m : trajectory::allMethods())
    if (methods_.value(static_cast<int>(m))->isChecked()) s.methods.push_back(trajectory::methodName(m));
  return s;
}

bool TrajectoryPanel::applySetup(const session::TrajectorySetup& s, QString& error) {
  showSpec(s.path, s.knots, QString::fromStdString(s.placement));
  for (trajectory::Method m : trajectory::allMethods()) {
    QCheckBox* box = methods_.value(static_cast<int>(m));
    const QSignalBlocker b(box);
    box->setChecked(std::find(s.methods.begin(), s.methods.end(), trajectory::methodName(m)) != s.methods.end());
  }
  recompute();
  // A value outside a field's range is clamped by the field: say so rather than show another path.
  // (The fields show three decimals: a finer value is rounded, not refused.)
  const trajectory::PathSpec shown = spec();
  auto near = [](double a, double b) { return std::abs(a - b) <= 6e-4; };
  auto near3 = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return near(a.x(), b.x()) && near(a.y(), b.y()) && near(a.z(), b.z());
  };
  const bool relevant3 = s.path.type == "line" ? near3(shown.start, s.path.start) && near3(shown.end, s.path.end)
                                               : near3(shown.centre, s.path.centre) &&
                                                     (s.path.type != "ellipse" || (near3(shown.u, s.path.u) && near3(shown.v, s.path.v)));
  const bool relevant = s.path.type == "line" || (near(shown.a, s.path.a) && near(shown.b, s.path.b) &&
                                                  (s.path.type != "helix" || near(shown.pitch, s.path.pitch)));
  if (!relevant3 || !relevant || !near(shown.duration, s.path.duration)) {
    error = tr("a value of the path is outside what the fields take (points ±5 m, a and b 0–5 m, pitch ±5 m, "
               "duration ±100 s): the nearest is shown");
    return false;
  }
  error = errorText();
  return !hasError();
}

void TrajectoryPanel::reset() {
  for (QCheckBox* box : methods_) {
    const QSignalBlocker b(box);
    box->setChecked(true);
  }
  if (preset_->count() > 0) applyPreset(0);
  else recompute();
}

trajectory::PathSpec TrajectoryPanel::spec() const {
  trajectory::PathSpec s;
  s.type = type_->currentText().toStdString();
  auto get3 = [&](const char* vec) {
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = fields_.value(QStringLiteral("%1.%2").arg(vec, kAxes[k]))->value();
    return v;
  };
  s.start = get3("start"), s.end = get3("end"), s.centre = get3("centre"), s.u = get3("u"), s.v = get3("v");
  s.a = fields_.value(QStringLiteral("a"))->value();
  s.b = fields_.value(QStringLiteral("b"))->value();
  s.pitch = fields_.value(QStringLiteral("pitch"))->value();
  s.duration = fields_.value(QStringLiteral("duration"))->value();
  return s;
}

void TrajectoryPanel::recompute() {
  if (!robot_ || loading_) return;
  trajectory::StudyRequest req;
  req.path = spec();
  req.knots = knots_->value();
  if (!trajectory::parsePlacement(placement_->currentText().toStdString(), req.placement))
    return;  // the combo holds only known names
  req.methods.clear();
  for (trajectory::Method m : trajectory::allMethods())
    if (methods_.value(static_cast<int>(m))->isChecked()) req.methods.push_back(m);
  try {
    auto result = std::make_shared<trajectory::StudyResult>(trajectory::runStudy(*robot_, req, robot_->homeConfiguration()));
    study_ = result;
    QStringList notes;
    for (const auto& w : result->warnings) notes << QString::fromStdString(w).toHtmlEscaped();
    message_->setText(notes.isEmpty() ? tr("<span style='color:#080'>%1 knots on the %2, %3 method(s).</span>")
                                            .arg(req.knots)
                                            .arg(type_->currentText())
                                            .arg(req.methods.size())
                                      : tr("<span style='color:#a60'>%1</span>").arg(notes.join(QStringLiteral("<br>"))));
    error_.clear();
    emit studyChanged(study_);
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
    emit studyChanged(study_);  // the same study: listeners re-read hasError()
    message_->setText(tr("<span style='color:#c00'>Not updated: %1. %2</span>")
                          .arg(QString::fromStdString(e.what()).toHtmlEscaped(),
                               study_ ? tr("Showing the last valid trajectory.") : QString()));
  }
}

QString TrajectoryPanel::message() const { return message_->text(); }

void TrajectoryPanel::setPlaying(bool on) {
  if (play_->isChecked() != on) {
    play_->setChecked(on);  // toggled() comes back here
    return;
  }
  play_->setText(on ? tr("Pause") : tr("Play"));
  if (on) {
    if (study_ && animTime_ >= study_->path->duration()) animTime_ = 0;  // played to the end: again from the start
    timer_.start();
  } else {
    timer_.stop();
  }
}

bool TrajectoryPanel::playing() const { return timer_.isActive(); }

std::shared_ptr<const trajectory::JointTrajectory> TrajectoryPanel::currentTrajectory() const {
  if (!study_) return nullptr;
  trajectory::Method want;
  if (!trajectory::parseMethod(animMethod_->currentText().toStdString(), want)) return nullptr;
  for (const auto& e : study_->entries)
    if (e.method == want) return e.trajectory;
  return nullptr;
}

QString TrajectoryPanel::currentMethodName() const { return animMethod_->currentText(); }

void TrajectoryPanel::showFrame(double t) {
  const auto traj = currentTrajectory();
  if (!traj) return;
  const int n = traj->dof();
  Eigen::VectorXd q(n), qd(n), qdd(n);
  traj->evaluate(t, q, qd, qdd);
  emit animatedJoints(QVector<double>(q.data(), q.data() + n));
}

}  // namespace wb::widgets
