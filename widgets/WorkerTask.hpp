// SPDX-License-Identifier: Apache-2.0
#pragma once
// One long computation at a time off the GUI thread, as the panels run a fit or a controller
// study: the work runs on its own thread and may read a cancel flag and write a progress
// share; an exception it throws becomes an error text; when it ends, `done` runs on the
// owner's (GUI) thread with that text (empty on success). While it runs, `progressed` is
// emitted every poll interval with the share. Destroying the task cancels the work and waits
// for it, without calling `done`.
#include <QObject>
#include <QString>
#include <atomic>
#include <functional>

class QThread;
class QTimer;

namespace wb::widgets {

class WorkerTask : public QObject {
  Q_OBJECT
 public:
  explicit WorkerTask(QObject* parent = nullptr, int pollMs = 100);
  ~WorkerTask() override;

  /// False (and nothing started) while another work runs.
  bool start(std::function<void()> work, std::function<void(const QString& error)> done);
  bool running() const { return thread_ != nullptr; }
  void cancel() { cancel_ = true; }
  bool cancelRequested() const { return cancel_.load(); }
  /// What the work reads and writes (valid for the task's life).
  const std::atomic<bool>* cancelFlag() const { return &cancel_; }
  std::atomic<double>* progress() { return &progress_; }

 signals:
  void progressed(double share);

 private:
  void finish();

  QThread* thread_ = nullptr;
  QTimer* poll_;
  std::atomic<bool> cancel_{false};
  std::atomic<double> progress_{0.0};
  QString error_;
  std::function<void(const QString&)> done_;
};

}  // namespace wb::widgets
