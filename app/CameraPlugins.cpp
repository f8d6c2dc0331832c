// SPDX-License-Identifier: Apache-2.0
#include "CameraPlugins.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QPluginLoader>

#include "qt/Logging.hpp"

namespace wb::app {

QStringList CameraPlugins::searchPath() const {
  QStringList dirs;
  const QString env = qEnvironmentVariable("WB_PLUGIN_PATH");
  if (!env.isEmpty()) dirs += env.split(QLatin1Char(':'), Qt::SkipEmptyParts);
  // Installed: <prefix>/bin/workbench and <prefix>/lib/<arch>/tracking-workbench/plugins.
  const QString installed = QCoreApplication::applicationDirPath() + QStringLiteral("/../" WB_PLUGIN_INSTALL_SUBDIR);
  if (QDir(installed).exists()) {
    dirs << installed;
    return dirs;
  }
  dirs << QCoreApplication::applicationDirPath() + QStringLiteral("/../plugins");  // the build tree
  dirs << QStringLiteral(WB_PLUGIN_BUILD_DIR);
  return dirs;
}

void CameraPlugins::load() {
  errors_.clear();
  for (const QString& d : searchPath()) {
    QDir dir(d);
    if (!dir.exists()) continue;
    for (const QString& file : dir.entryList({QStringLiteral("libwb_camera_*.so")}, QDir::Files)) {
      QPluginLoader loader(dir.absoluteFilePath(file));
      QObject* obj = loader.instance();
      auto* f = obj ? qobject_cast<coreqt::CameraSourceFactory*>(obj) : nullptr;
      if (!f) {
        qCWarning(coreqt::lcPlugins).noquote()
            << dir.absoluteFilePath(file) << (obj ? "is not a camera source plugin" : qPrintable(loader.errorString()));
        errors_ << QStringLiteral("%1: %2").arg(dir.absoluteFilePath(file),
                                                obj ? QStringLiteral("not a camera source plugin") : loader.errorString());
        continue;
      }
      if (factories_.count(f->kind())) continue;  // the first in the search path wins
      factories_[f->kind()] = f;
    }
  }
}

const coreqt::CameraSourceFactory* CameraPlugins::factory(const std::string& kind) const {
  const auto it = factories_.find(kind);
  return it == factories_.end() ? nullptr : it->second;
}

QStringList CameraPlugins::kinds() const {
  QStringList out;
  if (factories_.count("synthetic")) out << QStringLiteral("synthetic");
  for (const auto& [k, f] : factories_)
    if (k != "synthetic") out << QString::fromStdString(k);
  return out;
}

}  // namespace wb::app
