// SPDX-License-Identifier: Apache-2.0
#include "IoNames.hpp"

#include <QObject>
#include <exception>

#include "link/IoNames.hpp"

namespace wb::widgets {

bool loadIoNames(const QString& file, IoNames& names, QString& error) {
  try {
    const link::IoNames read = link::loadIoNames(file.toStdString());
    IoNames out;
    out.source = file;
    for (const auto& [bit, name] : read.inputs) out.inputs.insert(bit, QString::fromStdString(name));
    for (const auto& [bit, name] : read.outputs) out.outputs.insert(bit, QString::fromStdString(name));
    names = out;
    return true;
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
    return false;
  }
}

}  // namespace wb::widgets
