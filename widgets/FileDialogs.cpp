// SPDX-License-Identifier: Apache-2.0
#include "FileDialogs.hpp"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QSettings>
#include <QStandardPaths>

namespace wb::widgets {

namespace {
QString key(const QString& kind) { return QStringLiteral("dialogs/") + kind; }
}  // namespace

QString dialogStart(const QString& kind, const QString& fileName) {
  QString dir = QSettings().value(key(kind)).toString();
  if (dir.isEmpty() || !QFileInfo(dir).isDir()) {
    dir = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
    if (dir.isEmpty() || !QFileInfo(dir).isDir()) dir = QDir::homePath();
  }
  return fileName.isEmpty() ? dir : QDir(dir).filePath(fileName);
}

void rememberDialogDir(const QString& kind, const QString& path) {
  if (path.isEmpty()) return;
  QSettings().setValue(key(kind), QFileInfo(path).absolutePath());
}

QString openFileName(QWidget* parent, const QString& kind, const QString& caption, const QString& filter) {
  const QString p = QFileDialog::getOpenFileName(parent, caption, dialogStart(kind), filter, nullptr,
                                                 QFileDialog::DontUseNativeDialog);
  rememberDialogDir(kind, p);
  return p;
}

QString saveFileName(QWidget* parent, const QString& kind, const QString& caption, const QString& fileName,
                     const QString& filter) {
  const QString p = QFileDialog::getSaveFileName(parent, caption, dialogStart(kind, fileName), filter, nullptr,
                                                 QFileDialog::DontUseNativeDialog);
  rememberDialogDir(kind, p);
  return p;
}

}  // namespace wb::widgets
