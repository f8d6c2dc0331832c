// SPDX-License-Identifier: Apache-2.0
#pragma once
// The window's session file: File → New / Open / Save / Save as / Recent sessions, the window
// title naming the file and marking unsaved changes, the question before changes are lost,
// and crash safety: an autosave copy (every 60 s and after a change that took a while, such
// as a fit) that the next start offers to restore when the run before did not end cleanly.
#include <QLockFile>
#include <QObject>
#include <QStringList>
#include <QTimer>
#include <memory>
#include <string>

#include "session/Session.hpp"

class QMenu;
class QWidget;

namespace wb::app {

class MainWindow;

class SessionKeeper : public QObject {
  Q_OBJECT
 public:
  explicit SessionKeeper(MainWindow* window);
  ~SessionKeeper() override;

  /// New, Open..., Open recent, Save, Save as... into the File menu.
  void addMenuActions(QMenu* file);

  /// Open a session file. The problems (parts left at their default) are listed in a dialog
  /// unless `quiet`, and in `problems`; false (and nothing changed) when the file is refused.
  bool open(const QString& path, bool quiet = false, QStringList* problems = nullptr, QString* error = nullptr);
  /// Save to the current file (Save as when there is none); false with `error` set.
  bool save(QString* error = nullptr);
  bool saveAs(const QString& path, QString* error = nullptr);
  /// Back to a new session: the default robot and panels, no file.
  bool newSession();

  QString path() const { return path_; }
  /// What would be saved differs from what was saved (or opened).
  bool modified() const;
  /// Compare now (a timer does it every second).
  void refresh();
  /// What the window shows now is what is kept (after a start's own setting up).
  void markSaved();
  QStringList recentFiles() const;

  /// Before work would be lost: when there are unsaved changes, ask Save / Discard / Cancel.
  /// True when it may go on.
  bool maybeKeep(const QString& doing);

  /// The autosave copy's file (in the per-user data folder, or as set for a test).
  QString autosavePath() const { return autosavePath_; }
  void setAutosavePath(const QString& file);
  /// Write the autosave copy now, when there is something unsaved to keep.
  void autosaveNow();
  /// At start: whether the last run left an autosave copy (it did not end cleanly).
  bool hasCrashCopy() const;
  /// Offer to restore that copy (ask: a question; else restored without asking); true when
  /// restored. Declined: the copy is removed.
  bool offerRestore(bool ask);
  /// The run ends normally: the autosave copy goes.
  void endCleanly();

 signals:
  void titleChanged();

 private:
  std::string snapshot() const;
  QString chooseFile(const QString& title);
  bool confirmRobot(const session::RobotRef& r, bool quiet, QString& why);  // the save dialog, with the suffix and its overwrite question
  void remember(const QString& path);
  void refreshRecentMenu();
  void refreshTitle();

  MainWindow* window_;
  QString path_;
  std::string saved_, autosaved_;
  bool modified_ = false;
  QTimer poll_, autosave_;
  QString autosavePath_;
  std::unique_ptr<QLockFile> lock_;  // held while this run owns the autosave copy
  bool crashCopy_ = false;
  QMenu* recentMenu_ = nullptr;
};

}  // namespace wb::app
