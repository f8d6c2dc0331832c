// SPDX-License-Identifier: Apache-2.0
#pragma once
// main() for widget tests: isolated settings and data (autosave copies), VTK's surface format, and a clean skip (exit 77)
// when a test that needs an X server runs without one.
#include <QApplication>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QVTKOpenGLStereoWidget.h>
#include <cstdio>
#include <cstdlib>

#define WB_WIDGET_TEST_MAIN(TestClass)                                           \
  int main(int argc, char** argv) {                                              \
    const QByteArray platform = qgetenv("WB_TEST_PLATFORM");                     \
    if (platform == "xcb" && qgetenv("DISPLAY").isEmpty()) {                     \
      std::fprintf(stderr, "SKIP: needs an X server (run under xvfb-run)\n");    \
      return 77;                                                                 \
    }                                                                            \
    QTemporaryDir config;                                                        \
    qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());                     \
    qputenv("XDG_DATA_HOME", config.path().toLocal8Bit());                       \
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());   \
    QApplication app(argc, argv);                                                \
    QApplication::setOrganizationName(QStringLiteral("TrackingWorkbenchTests")); \
    QApplication::setApplicationName(QStringLiteral(#TestClass));                \
    TestClass t;                                                                 \
    return QTest::qExec(&t, argc, argv);                                         \
  }
