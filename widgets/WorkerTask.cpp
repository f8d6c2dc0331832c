// SPDX-License-Identifier: Apache-2.0
#include "WorkerTask.hpp"

#include <QThread>
#include <QTimer>
#include <exception>

namespace wb::widgets {

WorkerTask::WorkerTask(QObject* parent, int pollMs) : QObject(parent), poll_(new QTimer(this)) {
  poll_->setInterval(pollMs);
  connect(poll_, &QTimer::timeout, this, [this] { emit progressed(progress_.load()); });
}

WorkerTask::~WorkerTask() {
  if (!thread_) return;
  cancel_ = true;
  thread_->disconnect(this);
  thread_->wait();
  delete thread_;
}

bool WorkerTask::start(std::function<void()> work, std::function<void(const QString& error)> done) {
  if (thread_) return false;
  cancel_ = false;
  progress_ = 0;
  error_.clear();
  done_ = std::move(done);
  thread_ = QThread::create([this, work = std::move(work)] {
    try {
      work();
    } catch (const std::exception& e) {
      error_ = QString::fromStdString(e.what());
    } catch (...) {
      error_ = tr("an unexpected error stopped it");
    }
  });
  connect(thread_, &QThread::finished, this, &WorkerTask::finish);
  poll_->start();
  thread_->start();
  return true;
}

void WorkerTask::finish() {
  poll_->stop();
  thread_->deleteLater();
  thread_ = nullptr;
  emit progressed(progress_.load());
  // Moved out first: `done` may start the next work.
  auto done = std::move(done_);
  done_ = nullptr;
  if (done) done(error_);
}

}  // namespace wb::widgets
