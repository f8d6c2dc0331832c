// SPDX-License-Identifier: Apache-2.0
#pragma once
// The soak: the workbench left running as an operator leaves it (the engine following a
// looping trajectory, the cameras on, the jitter and servo plots shown, a recording on),
// sampled every few seconds into a CSV: resident memory, CPU of the process and of each
// part (by thread), samples dropped, frames drawn. Over the last seconds a bare
// clock_nanosleep loop at the engine's period runs beside the engine, under the same load,
// and the two wake latencies are compared; a summary (JSON beside the CSV,
// and on stdout) gives the figures and whether the bounds held: memory growth after the
// warm-up and samples dropped. `workbench --soak SECONDS`; see --help.
#include <QElapsedTimer>
#include <QFile>
#include <QObject>
#include <QString>
#include <QTimer>
#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "engine/TimingStats.hpp"

namespace wb::app {

class MainWindow;

struct SoakOptions {
  double seconds = 3600;      ///< how long the engine runs
  double every = 10;          ///< s between rows
  double warmup = -1;         ///< s before the memory baseline; < 0: min(300, seconds / 2)
  double bareSeconds = -1;    ///< s of the bare loop, beside the engine at the end; < 0: min(30, max(5, seconds / 20))
  bool moving = true;         ///< loop the Trajectory panel's trajectory (false: the arm at rest)
  double maxRssGrowthMb = 5;  ///< bound on the resident memory's growth after the warm-up
  QString csv = QStringLiteral("soak.csv");
};

class Soak : public QObject {
  Q_OBJECT
 public:
  Soak(MainWindow& window, SoakOptions o, QObject* parent = nullptr);
  ~Soak() override;
  /// Start (the window shown, the engine connected). False with `error`.
  bool start(QString& error);

 private:
  void tick();
  void writeRow(double t);
  void startBareLoop();
  void finish();
  double elapsed() const { return clock_.elapsed() * 1e-3; }

  MainWindow& w_;
  SoakOptions o_;
  QTimer timer_;
  QElapsedTimer clock_;
  QFile csv_;
  QString recording_;
  engine::TimingStats wake_, wakeBeside_;  // all cycles; the cycles while the bare loop ran
  double nextRow_ = 0, lastT_ = 0, lastCpu_ = 0, lastEngineCpu_ = 0;
  std::map<std::string, double> lastThreads_;
  std::uint64_t lastFrames_ = 0;
  double baselineRss_ = -1, maxRss_ = 0, lastRss_ = 0, cpuSum_ = 0, engineCpuSum_ = 0, framesSum_ = 0;
  int rows_ = 0, measuredRows_ = 0;
  std::uint64_t cycles_ = 0, dropped_ = 0, motions_ = 0;
  QString stop_;
  bool finishing_ = false;
  double movingSum_ = 0;
  static constexpr double kMinMovingShare = 0.05;
  std::uint64_t lastCycles_ = 0, lastMovingCycles_ = 0;
  double period_ = 0;
  // The bare loop's thread is made at the start and waits for its turn: the engine locks all
  // memory (mlockall), so a thread made later would add its whole stack (8 MB) to the
  // resident size and read as growth.
  std::unique_ptr<std::thread> bare_;
  std::mutex bareMutex_;
  std::condition_variable bareWake_;
  bool bareGo_ = false, bareCancel_ = false;  // written by the window's thread, under the mutex
  std::atomic<bool> bareDone_{false};
  engine::TimingStats bareStats_;
};

}  // namespace wb::app
