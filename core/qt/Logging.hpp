// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Qt side's logging categories. Warnings show by default; `workbench --verbose` turns
// on everything (QT_LOGGING_RULES works as well, e.g. "wb.engine.debug=true").
#include <QLoggingCategory>

namespace wb::coreqt {
Q_DECLARE_LOGGING_CATEGORY(lcEngine)   ///< wb.engine: connect, disconnect, stops
Q_DECLARE_LOGGING_CATEGORY(lcLink)     ///< wb.link: link errors
Q_DECLARE_LOGGING_CATEGORY(lcVision)   ///< wb.vision: cameras started, stopped, failed
Q_DECLARE_LOGGING_CATEGORY(lcPlugins)  ///< wb.plugins: camera plugins found and refused
Q_DECLARE_LOGGING_CATEGORY(lcUi)       ///< wb.ui: robots loaded, window layout
/// Every wb.* category at every level (for --verbose).
void enableVerboseLogging();
}  // namespace wb::coreqt
