// SPDX-License-Identifier: Apache-2.0
#pragma once
// File dialogs that open where the user last was: the directory last used for the same kind
// of file (remembered in QSettings), else the documents folder, never the program's or the
// source tree's directory. Qt's own dialog (not the platform's) so that the E-STOP guard can
// put its button above it.
#include <QString>

class QWidget;

namespace wb::widgets {

/// Where a dialog for `kind` ("robot", "recording", "export", ...) starts: the directory last
/// used for it, else the documents folder, else home; with `fileName` appended when given.
QString dialogStart(const QString& kind, const QString& fileName = QString());
/// Remember the directory of `path` for `kind` (nothing for an empty path).
void rememberDialogDir(const QString& kind, const QString& path);

QString openFileName(QWidget* parent, const QString& kind, const QString& caption, const QString& filter);
QString saveFileName(QWidget* parent, const QString& kind, const QString& caption, const QString& fileName,
                     const QString& filter);

}  // namespace wb::widgets
