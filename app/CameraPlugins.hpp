// SPDX-License-Identifier: Apache-2.0
#pragma once
// Finds the camera plugin modules (QPluginLoader) in $WB_PLUGIN_PATH, next to the
// executable (../plugins) and in the build tree, and keeps one factory per source kind.
#include <QObject>
#include <QStringList>
#include <map>
#include <string>

#include "qt/CameraSourceFactory.hpp"

namespace wb::app {

class CameraPlugins {
 public:
  /// Load every plugin found; problems (a module Qt refuses, a duplicate kind) go to errors().
  void load();
  const coreqt::CameraSourceFactory* factory(const std::string& kind) const;
  /// The kinds found, synthetic first.
  QStringList kinds() const;
  QStringList searchPath() const;
  const QStringList& errors() const { return errors_; }

 private:
  std::map<std::string, coreqt::CameraSourceFactory*> factories_;  // owned by Qt's plugin loader
  QStringList errors_;
};

}  // namespace wb::app
