// SPDX-License-Identifier: Apache-2.0
#pragma once
// Names of I/O bits for the I/O panel: link::IoNames (the file format and its checks, in
// core) held as Qt strings.
#include <QHash>
#include <QString>

namespace wb::widgets {

struct IoNames {
  QHash<int, QString> inputs, outputs;
  QString source;  ///< the file they came from
};

/// False with `error` naming the file and what is wrong (the names are left unchanged).
bool loadIoNames(const QString& file, IoNames& names, QString& error);

}  // namespace wb::widgets
