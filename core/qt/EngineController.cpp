// SPDX-License-Identifier: Apache-2.0
#include "qt/EngineController.hpp"

#include "link/LinkFactory.hpp"
#include "qt/Logging.hpp"

namespace wb::coreqt {

EngineController::EngineController(QObject* parent) : QObject(parent) {
  timer_.setInterval(20);
  connect(&timer_, &QTimer::timeout, this, &EngineController::poll);
  batch_.reserve(1024);
  // The heartbeat comes from this thread's event loop: a blocked GUI thread stops beating.
  heartbeat_.setInterval(50);
  connect(&heartbeat_, &QTimer::timeout, this, [this] {
    if (engine_) engine_->heartbeat();
  });
}

void EngineController::eStop() {
  if (engine_) engine_->requestEStop();
}

void EngineController::setLivenessTimeout(double seconds) {
  liveness_ = seconds > 0 ? seconds : 0;
  if (engine_) engine_->watchHeartbeat(liveness_);
}

EngineController::~EngineController() { disconnectLink(); }

bool EngineController::connectLink(const QString& spec, std::shared_ptr<const model::RobotModel> model, double period,
                                   QString& error, const Eigen::VectorXd& simStart) {
  disconnectLink();
  if (!model) {
    error = tr("no robot loaded");
    return false;
  }
  link::LinkOptions o;
  o.period = period;
  o.simStart = simStart;
  if (spec == QLatin1String("sim")) o.simAxes = simAxes_;
  std::string err;
  auto lnk = link::makeLink(spec.toStdString(), *model, o, err);
  if (!lnk) {
    error = QString::fromStdString(err);
    qCWarning(lcLink).noquote() << "no link to" << spec << ":" << error;
    return false;
  }
  const QString name = QString::fromStdString(lnk->describe());
  std::unique_ptr<engine::Engine> e;
  try {
    e = std::make_unique<engine::Engine>(model, std::move(lnk));
  } catch (const std::exception& ex) {
    error = QString::fromStdString(ex.what());
    return false;
  }
  if (!e->open(err)) {
    error = QString::fromStdString(err);
    qCWarning(lcLink).noquote() << "cannot open" << name << ":" << error;
    return false;
  }
  model_ = std::move(model);
  engine_ = std::move(e);
  forward_ = std::make_unique<concurrency::SpscRing<engine::CycleSample>>(1 << 15);
  drain_ = std::make_unique<record::SampleDrain>(engine_->samples(), forward_.get());
  drain_->start();
  engine_->heartbeat();
  engine_->watchHeartbeat(liveness_);
  engine_->start();
  heartbeat_.start();
  linkName_ = name;
  status_ = {};
  timer_.start();
  qCInfo(lcEngine).noquote() << "engine running on" << name << "period" << period * 1e3 << "ms, liveness" << liveness_ << "s";
  emit connectionChanged(true);
  return true;
}

void EngineController::disconnectLink() {
  if (!engine_) return;
  timer_.stop();
  heartbeat_.stop();
  engine_->stop();
  drain_->stop();
  poll();
  drain_.reset();
  engine_.reset();
  forward_.reset();
  model_.reset();
  qCInfo(lcEngine).noquote() << "engine stopped on" << linkName_;
  linkName_.clear();
  emit connectionChanged(false);
}

EngineController::AxisApplied EngineController::applySimAxis(const link::AxisResponse& r,
                                                             const std::function<bool(QString&)>& reconnect, QString& error) {
  const std::vector<link::AxisResponse> before = simAxes_;
  std::vector<link::AxisResponse> axes;
  for (const auto& a : before)
    if (a.axis != r.axis) axes.push_back(a);
  axes.push_back(r);
  simAxes_ = std::move(axes);
  if (!connected() || !linkName_.startsWith(QLatin1String("sim"))) return AxisApplied::FromNextConnection;
  if (reconnect(error)) return AxisApplied::Reconnected;
  simAxes_ = before;  // the model does not fit this link: keep what ran
  QString again;
  if (!reconnect(again)) qCWarning(lcLink).noquote() << "the simulated link did not come back:" << again;
  return AxisApplied::Refused;
}

bool EngineController::post(engine::EngineCommand c) { return engine_ && engine_->post(std::move(c)); }

bool EngineController::startRecording(const QString& path, QString& error) {
  if (!drain_) {
    error = tr("not connected");
    return false;
  }
  record::RunInfo info{model_->name, linkName_.toStdString(), "interactive", engine_->period(), model_->dof(), model_};
  std::string err;
  if (!drain_->startRecording(path.toStdString(), info, err)) {
    error = QString::fromStdString(err);
    return false;
  }
  return true;
}

void EngineController::stopRecording() {
  if (drain_) drain_->stopRecording();
}

void EngineController::poll() {
  if (!forward_) return;
  batch_.clear();
  engine::CycleSample s;
  while (forward_->tryPop(s)) batch_.push_back(s);
  if (!batch_.empty()) emit samplesArrived(batch_);
  if (engine_) {
    engine_->collectReleased();
    engine::EngineStatus st;
    if (engine_->status().read(st)) {
      if (st.stop != status_.stop && st.stop != engine::StopReason::None)
        qCWarning(lcEngine).noquote() << "stopped:" << engine::stopReasonText(st.stop);
      status_ = st;
      emit statusChanged(status_);
    }
  }
}

}  // namespace wb::coreqt
