// SPDX-License-Identifier: Apache-2.0
#include "SessionKeeper.hpp"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>

#include "FileDialogs.hpp"
#include "MainWindow.hpp"
#include "ProgramPanel.hpp"
#include "qt/EngineController.hpp"
#include "session/SessionFile.hpp"

namespace wb::app {

namespace {
constexpr int kRecent = 8;
const QString kRecentKey = QStringLiteral("session/recent");
const QString kAutosaveOfKey = QStringLiteral("session/autosave_of");
std::string savedBy() { return std::string("Tracking Workbench ") + WB_VERSION; }
}  // namespace

SessionKeeper::SessionKeeper(MainWindow* window) : QObject(window), window_(window) {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation);
  QDir().mkpath(dir);
  setAutosavePath(dir + QStringLiteral("/autosave.wbsession"));
  poll_.setInterval(1000);
  connect(&poll_, &QTimer::timeout, this, &SessionKeeper::refresh);
  poll_.start();
  autosave_.setInterval(60000);
  connect(&autosave_, &QTimer::timeout, this, &SessionKeeper::autosaveNow);
  autosave_.start();
}

SessionKeeper::~SessionKeeper() = default;

void SessionKeeper::setAutosavePath(const QString& file) {
  lock_.reset();
  autosavePath_ = file;
  auto lock = std::make_unique<QLockFile>(file + QStringLiteral(".lock"));
  lock->setStaleLockTime(0);  // stale only when the run that holds it is gone
  crashCopy_ = false;
  if (!lock->tryLock(0)) {  // another workbench owns the copy: this one keeps none, and says so
    window_->statusBar()->showMessage(
        tr("Another workbench is running and keeps the autosave copy: this one keeps none (save your work)"), 15000);
    return;
  }
  lock_ = std::move(lock);
  crashCopy_ = QFileInfo::exists(file);
}

void SessionKeeper::addMenuActions(QMenu* file) {
  QAction* n = file->addAction(tr("&New session"), this, [this] {
    if (maybeKeep(tr("starting a new session"))) newSession();
  });
  n->setShortcut(QKeySequence::New);
  QAction* o = file->addAction(tr("&Open session..."), this, [this] {
    if (!maybeKeep(tr("opening another session"))) return;
    const QString p = widgets::openFileName(window_, QStringLiteral("session"), tr("Open session"),
                                            tr("Sessions (*.wbsession);;All files (*)"));
    if (!p.isEmpty()) open(p);
  });
  o->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
  recentMenu_ = file->addMenu(tr("Open &recent session"));
  refreshRecentMenu();
  QAction* s = file->addAction(tr("&Save session"), this, [this] { save(); });
  s->setShortcut(QKeySequence::Save);
  QAction* sa = file->addAction(tr("Save session &as..."), this, [this] {
    const QString p = chooseFile(tr("Save session as"));
    if (!p.isEmpty()) saveAs(p);
  });
  sa->setShortcut(QKeySequence::SaveAs);
}

// What counts as a change: not the dock layout (moving a dock is not work to lose) and not the
// pose (a connected arm moves it; the one saved is the one at the time of saving).
std::string SessionKeeper::snapshot() const {
  session::Session s = window_->captureSession(false);
  s.joints.clear();
  return session::sessionToJson(s, {});
}

void SessionKeeper::markSaved() {
  saved_ = snapshot();
  modified_ = false;
  // What the copy kept is saved (or was just replaced by another session): it goes.
  if (lock_ && !crashCopy_) QFile::remove(autosavePath_);
  autosaved_.clear();
  refreshTitle();
}

bool SessionKeeper::modified() const { return modified_; }

void SessionKeeper::refresh() {
  if (!window_->robot()) return;
  if (saved_.empty()) {  // the first look: what the window started with is not a change
    markSaved();
    return;
  }
  const bool m = snapshot() != saved_;
  if (m == modified_) return;
  modified_ = m;
  refreshTitle();
}

void SessionKeeper::refreshTitle() {
  window_->updateTitle();
  emit titleChanged();
}

// Another robot means another engine model: the link is disconnected (a simulated arm
// reconnects, re-homed). Asked first, as switching the robot by hand is; unattended (quiet)
// only a simulated arm is switched. False: `why` says why, or is empty when the user said no.
bool SessionKeeper::confirmRobot(const session::RobotRef& r, bool quiet, QString& why) {
  auto* engine = window_->engine();
  if (!engine->connected() || (r.name.empty() && r.file.empty()) || r == window_->robotRef()) return true;
  const QString robot = QString::fromStdString(r.name.empty() ? r.file : r.name);
  const bool sim = engine->linkName().startsWith(QLatin1String("sim"));
  const QString what = sim ? tr("The session's robot is %1: the simulated arm is reconnected with it and starts in "
                                "its ready pose (the arm is re-homed).")
                                 .arg(robot)
                           : tr("The session's robot is %1: the engine disconnects from %2; connect again for it.")
                                 .arg(robot, engine->linkName());
  if (quiet) {
    if (sim) return true;
    why = what;
    return false;
  }
  return QMessageBox::question(window_, tr("Switch the robot?"), what, QMessageBox::Yes | QMessageBox::Cancel,
                               QMessageBox::Cancel) == QMessageBox::Yes;
}

bool SessionKeeper::open(const QString& path, bool quiet, QStringList* problemsOut, QString* errorOut) {
  auto refuse = [&](const QString& title, const QString& why) {
    if (errorOut) *errorOut = why;
    if (!quiet) QMessageBox::warning(window_, title, why);
    window_->statusBar()->showMessage(tr("Session not opened: %1").arg(why), 10000);
    return false;
  };
  if (window_->engine()->moving())
    return refuse(tr("Session not opened"), tr("The arm is moving: stop it before opening a session."));
  const QString file = QFileInfo(path).absoluteFilePath();
  session::LoadedSession loaded;
  try {
    loaded = session::loadSession(file.toStdString());
  } catch (const std::exception& e) {
    return refuse(tr("Session not opened"), tr("Nothing was changed.\n\n%1").arg(QString::fromStdString(e.what())));
  }
  QString why;
  if (!confirmRobot(loaded.session.robot, quiet, why)) {
    if (!why.isEmpty()) return refuse(tr("Session not opened"), why);
    if (errorOut) *errorOut = tr("cancelled");
    return false;
  }
  QStringList problems;
  for (const auto& p : loaded.problems) problems << QString::fromStdString(p);
  for (const QString& p : window_->applySession(loaded.session)) problems << file + QStringLiteral(": ") + p;
  path_ = file;
  remember(path_);
  markSaved();
  if (!problems.isEmpty()) {
    // What was not applied is not in the window: saving now would drop it, so it shows as a change.
    saved_ = "{}";
    modified_ = true;
    refreshTitle();
  }
  if (problemsOut) *problemsOut = problems;
  if (!problems.isEmpty() && !quiet)
    QMessageBox::warning(window_, tr("Session opened in part"),
                         tr("Opened %1. These parts were not applied (each stays as a new window has it, or as it "
                            "was):\n\n• %2")
                             .arg(QFileInfo(path).fileName(), problems.join(QStringLiteral("\n• "))));
  const QString pose = window_->takePoseNote();
  window_->statusBar()->showMessage((problems.isEmpty() ? tr("Opened session %1").arg(path_)
                                                        : tr("Opened session %1 (%2 part(s) not applied)")
                                                              .arg(path_)
                                                              .arg(problems.size())) +
                                        (pose.isEmpty() ? QString() : QStringLiteral("; ") + pose),
                                    10000);
  return true;
}

bool SessionKeeper::save(QString* error) {
  if (path_.isEmpty()) {
    const QString p = chooseFile(tr("Save session"));
    if (p.isEmpty()) {
      if (error) *error = tr("no file chosen");
      return false;
    }
    return saveAs(p, error);
  }
  return saveAs(path_, error);
}

QString SessionKeeper::chooseFile(const QString& title) {
  QString p = widgets::saveFileName(window_, QStringLiteral("session"), title,
                                    path_.isEmpty() ? QStringLiteral("work.wbsession") : QFileInfo(path_).fileName(),
                                    tr("Sessions (*.wbsession)"));
  if (p.isEmpty() || !QFileInfo(p).suffix().isEmpty()) return p;
  // The dialog asked about "work"; "work.wbsession" is what gets written: ask about that one.
  p += QStringLiteral(".wbsession");
  if (QFileInfo::exists(p) &&
      QMessageBox::question(window_, title, tr("%1 already exists. Replace it?").arg(QFileInfo(p).fileName()),
                            QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel) != QMessageBox::Yes)
    return {};
  return p;
}

bool SessionKeeper::saveAs(const QString& pathIn, QString* errorOut) {
  QString path = QFileInfo(pathIn).absoluteFilePath();
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".wbsession");  // "work" -> "work.wbsession"
  std::string error;
  if (!session::saveSession(window_->captureSession(), path.toStdString(), error, savedBy())) {
    const QString why = QString::fromStdString(error);
    if (errorOut) *errorOut = why;
    window_->statusBar()->showMessage(tr("Session not saved: %1").arg(why), 10000);
    QMessageBox::warning(window_, tr("Session not saved"), why);
    return false;
  }
  path_ = path;
  remember(path_);
  markSaved();
  window_->statusBar()->showMessage(tr("Saved session %1").arg(path_), 5000);
  return true;
}

bool SessionKeeper::newSession() {
  if (window_->engine()->moving()) {
    window_->statusBar()->showMessage(tr("No new session: the arm is moving; stop it first"), 10000);
    return false;
  }
  session::Session fresh;
  fresh.robot.name = "rv2f";
  QString why;
  if (!confirmRobot(fresh.robot, false, why)) return false;
  const QStringList problems = window_->applySession(fresh);
  path_.clear();
  markSaved();
  window_->statusBar()->showMessage(problems.isEmpty() ? tr("New session")
                                                       : tr("New session: %1").arg(problems.join(QStringLiteral("; "))),
                                    5000);
  return true;
}

bool SessionKeeper::maybeKeep(const QString& doing) {
  refresh();
  const bool program = window_->programPanel()->modified();
  if (!modified_ && !program) return true;
  QString text = modified_ ? tr("The session %1 has changes that are not saved. Save them before %2?")
                                 .arg(path_.isEmpty() ? tr("(new)") : QFileInfo(path_).fileName(), doing)
                           : tr("Go on %1?").arg(doing);
  // A session keeps the program's file, not its edits: those are saved in the Program panel.
  if (program)
    text += QStringLiteral("\n\n") + tr("The program in the Program panel has edits that are not saved in its file; "
                                        "they are lost unless you save them there first (Cancel, then Program → Save).");
  QMessageBox box(QMessageBox::Question, tr("Unsaved changes"), text,
                  modified_ ? QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel
                            : QMessageBox::Discard | QMessageBox::Cancel,
                  window_);
  box.setDefaultButton(QMessageBox::Save);
  const int answer = box.exec();
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

void SessionKeeper::autosaveNow() {
  if (!lock_ || crashCopy_) return;  // not ours, or a copy the next start must still offer
  refresh();
  if (!modified_) {
    if (!autosaved_.empty()) QFile::remove(autosavePath_);
    autosaved_.clear();
    return;
  }
  const std::string snap = snapshot();
  if (snap == autosaved_) return;
  std::string error;
  if (!session::saveSession(window_->captureSession(), autosavePath_.toStdString(), error, savedBy())) {
    window_->statusBar()->showMessage(tr("Autosave failed: %1").arg(QString::fromStdString(error)), 10000);
    return;
  }
  QSettings().setValue(kAutosaveOfKey, path_);
  autosaved_ = snap;
}

bool SessionKeeper::hasCrashCopy() const { return crashCopy_; }

bool SessionKeeper::offerRestore(bool ask) {
  if (!crashCopy_) return false;
  if (ask) {
    const QDateTime when = QFileInfo(autosavePath_).lastModified();
    QMessageBox box(QMessageBox::Question, tr("Restore unsaved work?"),
                    tr("The workbench did not end normally last time. It kept your unsaved work at %1.\n\nRestore it?")
                        .arg(when.toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"))),
                    QMessageBox::NoButton, window_);
    QPushButton* restore = box.addButton(tr("Restore"), QMessageBox::AcceptRole);
    box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
    box.setDefaultButton(restore);
    box.exec();
    if (box.clickedButton() != restore) {
      QFile::remove(autosavePath_);
      crashCopy_ = false;
      return false;
    }
  }
  QStringList problems;
  QString error;
  const QString belongsTo = QSettings().value(kAutosaveOfKey).toString();
  const QString before = path_;
  // While it opens the copy is still the crash's: nothing removes it.
  if (!open(autosavePath_, !ask, &problems, &error)) {
    path_ = before;  // not restored and not discarded: the next start offers it again
    return false;
  }
  crashCopy_ = false;  // this run's copy from now on (kept until saved or a clean end)
  // The copy is not the session's file: it opens as unsaved work of the session it belongs to.
  path_ = belongsTo;
  saved_ = "{}";
  modified_ = true;
  refreshTitle();
  window_->statusBar()->showMessage(tr("Restored the unsaved work kept at the last run"), 8000);
  return true;
}

void SessionKeeper::endCleanly() {
  if (lock_ && !crashCopy_) QFile::remove(autosavePath_);
  if (lock_) lock_->unlock();
  lock_.reset();
}

QStringList SessionKeeper::recentFiles() const { return QSettings().value(kRecentKey).toStringList(); }

void SessionKeeper::remember(const QString& path) {
  if (path == autosavePath_) return;
  QStringList recent = recentFiles();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kRecent) recent.removeLast();
  QSettings().setValue(kRecentKey, recent);
  refreshRecentMenu();
}

void SessionKeeper::refreshRecentMenu() {
  if (!recentMenu_) return;
  recentMenu_->clear();
  const QStringList recent = recentFiles();
  for (const QString& p : recent)
    recentMenu_->addAction(QFileInfo(p).fileName() + QStringLiteral("  (") + QFileInfo(p).absolutePath() + QStringLiteral(")"),
                           this, [this, p] {
                             if (maybeKeep(tr("opening another session"))) open(p);
                           });
  if (recent.isEmpty()) recentMenu_->addAction(tr("(none yet)"))->setEnabled(false);
  else {
    recentMenu_->addSeparator();
    recentMenu_->addAction(tr("Clear the list"), this, [this] {
      QSettings().remove(kRecentKey);
      refreshRecentMenu();
    });
  }
}

}  // namespace wb::app
