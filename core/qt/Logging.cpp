// SPDX-License-Identifier: Apache-2.0
#include "qt/Logging.hpp"

namespace wb::coreqt {
Q_LOGGING_CATEGORY(lcEngine, "wb.engine", QtWarningMsg)
Q_LOGGING_CATEGORY(lcLink, "wb.link", QtWarningMsg)
Q_LOGGING_CATEGORY(lcVision, "wb.vision", QtWarningMsg)
Q_LOGGING_CATEGORY(lcPlugins, "wb.plugins", QtWarningMsg)
Q_LOGGING_CATEGORY(lcUi, "wb.ui", QtWarningMsg)

void enableVerboseLogging() { QLoggingCategory::setFilterRules(QStringLiteral("wb.*=true")); }
}  // namespace wb::coreqt
