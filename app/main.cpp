// SPDX-License-Identifier: Apache-2.0
// The Tracking Workbench GUI.
#include <QApplication>
#include <QCommandLineParser>
#include <QSettings>
#include <QSurfaceFormat>
#include <QElapsedTimer>
#include <QTimer>
#include <QVTKOpenGLStereoWidget.h>
#include <vtkOpenGLRenderWindow.h>
#include <cstdio>
#include <memory>

#include "ArmView.hpp"
#include "JointPanel.hpp"
#include "MainWindow.hpp"
#include "ProgramPanel.hpp"
#include "ReplayPanel.hpp"
#include "SessionKeeper.hpp"
#include "Soak.hpp"
#include "qt/EngineController.hpp"
#include "qt/Logging.hpp"

namespace {

// The command line, described once: the window's start and `--help` / `--version`, which
// must work without a display (man pages, a terminal on a server).
struct Options {
  QCommandLineOption robotOpt{QStringLiteral("robot"),
                              QStringLiteral("Shipped robot name or robot .json file (default: the last one, else rv2f)."),
                              QStringLiteral("name|file")};
  QCommandLineOption shotOpt{QStringLiteral("screenshot"),
                             QStringLiteral("Save a PNG of the window once it has rendered, then quit."), QStringLiteral("file")};
  QCommandLineOption jointsOpt{QStringLiteral("joints"),
                               QStringLiteral("Initial joint values q1,...,qn [rad, m] (with --screenshot: the pose shown)."),
                               QStringLiteral("q")};
  QCommandLineOption programOpt{QStringLiteral("program"),
                                QStringLiteral("Open a robot program (.wbprog.json) in the Program panel."), QStringLiteral("file")};
  QCommandLineOption sessionOpt{QStringLiteral("session"),
                                QStringLiteral("Open a session file (.wbsession): the robot, pose, panels and layout it keeps."),
                                QStringLiteral("file")};
  QCommandLineOption replayOpt{QStringLiteral("replay"),
                               QStringLiteral("Open a recording (CSV and its .json sidecar) in the Replay dock."),
                               QStringLiteral("file")};
  QCommandLineOption resetOpt{QStringLiteral("reset-layout"), QStringLiteral("Forget the saved window layout.")};
  QCommandLineOption panelOpt{
      QStringLiteral("panel"),
      QStringLiteral(
          "Bring docked panels to the front: joints, trajectory, jog, program, spline_errors, jitter, controllers, cameras, identification, servo, io, encoders, replay "
          "(comma-separated)."),
      QStringLiteral("names")};
  QCommandLineOption linkOpt{QStringLiteral("link"),
                             QStringLiteral("Start the engine on: sim (default, the built-in simulated arm), "
                                            "melfa://HOST[:PORT] (a MELFA controller or melfa-sim), or none."),
                             QStringLiteral("link"), QStringLiteral("sim")};
  QCommandLineOption periodOpt{QStringLiteral("period-ms"),
                               QStringLiteral("Engine cycle period in ms: 3.5 (CR800-R/D, default) or 7.11 (CR750, CR800-Q)."),
                               QStringLiteral("ms"), QStringLiteral("3.5")};
  QCommandLineOption sizeOpt{QStringLiteral("size"), QStringLiteral("Window size in pixels, e.g. 1600x1200."),
                             QStringLiteral("WxH")};
  QCommandLineOption camerasOpt{QStringLiteral("cameras"),
                                QStringLiteral(
                                    "Start the cameras: synthetic (default, three rendered views of the cell) or none; "
                                    "other sources are chosen in the Cameras panel."),
                                QStringLiteral("synthetic|none"), QStringLiteral("synthetic")};
  QCommandLineOption livenessOpt{QStringLiteral("liveness-ms"),
                                 QStringLiteral("Stop motion the window started when the window stops answering for this "
                                                "long, in ms (default 500; 0 turns the check off)."),
                                 QStringLiteral("ms"), QStringLiteral("500")};
  QCommandLineOption soakOpt{
      QStringLiteral("soak"),
      QStringLiteral("Run a soak for this many seconds: the engine follows the Trajectory panel's path in a loop with the "
                     "cameras, plots and a recording on; memory, CPU by part, drops and frames go to --soak-csv every "
                     "--soak-every s, then a bare-loop comparison and a summary (exit 1 if memory grew by --soak-max-growth-mb or more after "
                     "the warm-up, or samples were dropped)."),
      QStringLiteral("s")};
  QCommandLineOption soakCsvOpt{QStringLiteral("soak-csv"), QStringLiteral("Where the soak writes its rows (default soak.csv)."),
                                QStringLiteral("file"), QStringLiteral("soak.csv")};
  QCommandLineOption soakEveryOpt{QStringLiteral("soak-every"), QStringLiteral("Seconds between soak rows (default 10)."),
                                  QStringLiteral("s"), QStringLiteral("10")};
  QCommandLineOption soakGrowthOpt{QStringLiteral("soak-max-growth-mb"),
                                   QStringLiteral("The soak's bound on memory growth after the warm-up, in MB (default 5)."),
                                   QStringLiteral("MB"), QStringLiteral("5")};
  QCommandLineOption soakRestOpt{QStringLiteral("soak-rest"), QStringLiteral("Soak with the arm at rest (no trajectory).")};
  QCommandLineOption verboseOpt{QStringLiteral("verbose"),
                                QStringLiteral(
                                    "Log what the engine, links, cameras and plugins do (wb.* categories) on stderr.")};

  void describe(QCommandLineParser& cli) const {
    cli.setApplicationDescription(
        QStringLiteral("Tracking Workbench: trajectory tracking for the MELFA RV-2F, Stanford arm, IRp-6 and Puma 560.\n"
                       "Starts on the built-in simulated robot."));
    cli.addHelpOption();
    cli.addVersionOption();
    cli.addOptions(
        {robotOpt, sessionOpt, shotOpt, jointsOpt, programOpt, replayOpt, resetOpt, panelOpt, linkOpt, periodOpt, sizeOpt, camerasOpt, livenessOpt, soakOpt,
         soakCsvOpt, soakEveryOpt, soakGrowthOpt, soakRestOpt, verboseOpt});
  }
};

void nameTheApplication() {
  QCoreApplication::setOrganizationName(QStringLiteral("TrackingWorkbench"));
  QCoreApplication::setApplicationName(QStringLiteral("workbench"));
  QCoreApplication::setApplicationVersion(QStringLiteral(WB_VERSION));
}

bool asksForHelpOrVersion(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const QByteArray a(argv[i]);
    if (a == "-h" || a == "--help" || a == "--help-all" || a == "-?" || a == "-v" || a == "--version") return true;
  }
  return false;
}

// Qt's application object takes "--session ID" (as "-session ID", the X11 session manager's)
// and removes it from the arguments before any parser sees them: the workbench's own
// --session FILE is taken out of argv first. False when the file is missing.
bool takeSessionArgument(int& argc, char** argv, QString& file) {
  for (int i = 1; i < argc; ++i) {
    const QByteArray a(argv[i]);
    int used = 0;
    if (a == "--session") {  // "-session ID" stays: it is the X11 session manager's
      if (i + 1 >= argc) return false;
      file = QString::fromLocal8Bit(argv[i + 1]);
      used = 2;
    } else if (a.startsWith("--session=")) {
      file = QString::fromLocal8Bit(a.mid(10));
      used = 1;
    }
    if (used == 0) continue;
    for (int k = i; k + used < argc; ++k) argv[k] = argv[k + used];
    argc -= used;
    argv[argc] = nullptr;
    return !file.isEmpty();
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (asksForHelpOrVersion(argc, argv)) {  // no window, so no display needed
    QCoreApplication core(argc, argv);
    nameTheApplication();
    QCommandLineParser cli;
    Options().describe(cli);
    cli.process(core);  // prints and exits
    return 0;
  }
  // VTK's widget needs its OpenGL format set before the application exists.
  // The 3D view draws without multisampling (ArmView): its surface asks for none either.
  vtkOpenGLRenderWindow::SetGlobalMaximumNumberOfMultiSamples(0);
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  // Qt's own dialogs, not the platform's: the E-STOP guard puts its button above them.
  QApplication::setAttribute(Qt::AA_DontUseNativeDialogs);
  // Scale with the screen (150 %, 200 %): sizes in the code are device-independent pixels.
  QApplication::setAttribute(Qt::AA_EnableHighDpiScaling);
  QApplication::setAttribute(Qt::AA_UseHighDpiPixmaps);
  QString sessionFile;
  if (!takeSessionArgument(argc, argv, sessionFile)) {
    std::fprintf(stderr, "workbench: --session: the session file is missing (--session FILE)\n");
    return 2;
  }
  QApplication app(argc, argv);
  nameTheApplication();

  QCommandLineParser cli;
  const Options o;
  o.describe(cli);
  cli.process(app);
  if (cli.isSet(o.verboseOpt)) wb::coreqt::enableVerboseLogging();

  if (cli.isSet(o.resetOpt)) QSettings().remove(QStringLiteral("window"));
  wb::app::MainWindow window;
  const QString last = QSettings().value(QStringLiteral("robot/last"), QStringLiteral("rv2f")).toString();
  const QString robot = cli.isSet(o.robotOpt) ? cli.value(o.robotOpt) : last;
  if (!window.loadRobot(robot, cli.isSet(o.shotOpt))) {
    if (cli.isSet(o.robotOpt)) {
      std::fprintf(stderr, "workbench: cannot load robot '%s'\n", qPrintable(robot));
      if (cli.isSet(o.shotOpt)) return 2;
    }
    if (!window.loadRobot(QStringLiteral("rv2f"))) return 2;
  }
  if (!sessionFile.isEmpty()) {
    QStringList problems;
    QString error;
    if (!window.sessions()->open(sessionFile, true, &problems, &error)) {
      std::fprintf(stderr, "workbench: --session: %s\n", qPrintable(error));
      return 2;
    }
    for (const QString& p : problems) std::fprintf(stderr, "workbench: --session: left at its default: %s\n", qPrintable(p));
  }
  if (cli.isSet(o.jointsOpt)) {
    QVector<double> q;
    for (const QString& s : cli.value(o.jointsOpt).split(QLatin1Char(','))) {
      bool ok = false;
      q.push_back(s.toDouble(&ok));
      if (!ok) {
        std::fprintf(stderr, "workbench: --joints: '%s' is not a number\n", qPrintable(s));
        return 2;
      }
    }
    if (q.size() != window.robot()->dof()) {
      std::fprintf(stderr, "workbench: --joints: robot has %d joints, got %d values\n", window.robot()->dof(),
                   static_cast<int>(q.size()));
      return 2;
    }
    window.jointPanel()->setJointValues(q);
    window.publishJoints(window.jointPanel()->jointValues());  // the panel clamps to the limits
    window.setSimulatedStart(window.jointPanel()->jointValues());
  }
  if (cli.isSet(o.programOpt)) {
    QString error;
    if (!window.programPanel()->openFile(cli.value(o.programOpt), error)) {
      std::fprintf(stderr, "workbench: --program: %s\n", qPrintable(error));
      return 2;
    }
    window.raisePanel(QStringLiteral("program"));
  }
  if (cli.isSet(o.replayOpt)) {
    const QString file = cli.value(o.replayOpt);
    // The start's own open only: a later failed open in the dock is the dock's to report.
    auto once = std::make_shared<QMetaObject::Connection>();
    *once = QObject::connect(window.replayPanel(), &wb::widgets::ReplayPanel::opened, &window, [once](bool ok, const QString& error) {
      QObject::disconnect(*once);
      if (!ok) {
        std::fprintf(stderr, "workbench: --replay: %s\n", qPrintable(error));
        QApplication::exit(2);
      }
    });
    window.replayPanel()->openFile(file);
    window.raisePanel(QStringLiteral("replay"));
  }
  if (cli.isSet(o.panelOpt)) {
    const QStringList known{
        QStringLiteral("joints"), QStringLiteral("trajectory"),  QStringLiteral("jog"),     QStringLiteral("program"), QStringLiteral("spline_errors"),
        QStringLiteral("jitter"), QStringLiteral("controllers"), QStringLiteral("cameras"), QStringLiteral("identification"),
        QStringLiteral("servo"),  QStringLiteral("io"),          QStringLiteral("encoders"), QStringLiteral("replay")};
    for (const QString& name : cli.value(o.panelOpt).split(QLatin1Char(','))) {
      if (!known.contains(name)) {
        std::fprintf(stderr, "workbench: --panel: '%s' is not one of %s\n", qPrintable(name),
                     qPrintable(known.join(QStringLiteral(", "))));
        return 2;
      }
      window.raisePanel(name);
    }
  }
  bool periodOk = false;
  const double periodMs = cli.value(o.periodOpt).toDouble(&periodOk);
  if (!periodOk || !(periodMs >= 0.2 && periodMs <= 100)) {
    std::fprintf(stderr, "workbench: --period-ms: '%s' is not a period between 0.2 and 100 ms\n",
                 qPrintable(cli.value(o.periodOpt)));
    return 2;
  }
  bool livenessOk = false;
  const double livenessMs = cli.value(o.livenessOpt).toDouble(&livenessOk);
  if (!livenessOk || !(livenessMs >= 0 && livenessMs <= 60000)) {
    std::fprintf(stderr, "workbench: --liveness-ms: '%s' is not a time between 0 and 60000 ms\n",
                 qPrintable(cli.value(o.livenessOpt)));
    return 2;
  }
  window.engine()->setLivenessTimeout(livenessMs * 1e-3);
  const QString link = cli.value(o.linkOpt);
  if (link != QLatin1String("none") && !window.connectEngine(link, periodMs * 1e-3)) {
    std::fprintf(stderr, "workbench: --link %s: not connected (see the Jog panel)\n", qPrintable(link));
    if (cli.isSet(o.shotOpt) && link != QLatin1String("sim")) return 2;
  }
  const QString cameras = cli.value(o.camerasOpt);
  if (cameras != QLatin1String("synthetic") && cameras != QLatin1String("none")) {
    std::fprintf(stderr, "workbench: --cameras: '%s' is not synthetic or none\n", qPrintable(cameras));
    return 2;
  }
  if (cameras == QLatin1String("synthetic") && !window.startVision())
    std::fprintf(stderr, "workbench: cameras not started (see the Cameras panel)\n");
  if (cli.isSet(o.sizeOpt)) {
    const QStringList wh = cli.value(o.sizeOpt).split(QLatin1Char('x'));
    bool okW = false, okH = false;
    const int w = wh.size() == 2 ? wh[0].toInt(&okW) : 0, h = wh.size() == 2 ? wh[1].toInt(&okH) : 0;
    if (!okW || !okH || w < 400 || h < 300 || w > 8000 || h > 8000) {
      std::fprintf(stderr, "workbench: --size: '%s' is not WxH in pixels (at least 400x300)\n", qPrintable(cli.value(o.sizeOpt)));
      return 2;
    }
    window.setInitialSize(QSize(w, h));
  }
  wb::app::SoakOptions soak;
  if (cli.isSet(o.soakOpt)) {
    bool okS = false, okE = false;
    soak.seconds = cli.value(o.soakOpt).toDouble(&okS);
    soak.every = cli.value(o.soakEveryOpt).toDouble(&okE);
    if (!okS || !(soak.seconds >= 10 && soak.seconds <= 7 * 86400)) {
      std::fprintf(stderr, "workbench: --soak: '%s' is not a duration between 10 s and a week\n", qPrintable(cli.value(o.soakOpt)));
      return 2;
    }
    if (!okE || !(soak.every >= 1 && soak.every <= soak.seconds)) {
      std::fprintf(stderr, "workbench: --soak-every: '%s' is not between 1 s and the soak's duration\n",
                   qPrintable(cli.value(o.soakEveryOpt)));
      return 2;
    }
    bool okG = false;
    soak.maxRssGrowthMb = cli.value(o.soakGrowthOpt).toDouble(&okG);
    if (!okG || !(soak.maxRssGrowthMb > 0 && soak.maxRssGrowthMb <= 100000)) {
      std::fprintf(stderr, "workbench: --soak-max-growth-mb: '%s' is not a size in MB above 0\n",
                   qPrintable(cli.value(o.soakGrowthOpt)));
      return 2;
    }
    soak.csv = cli.value(o.soakCsvOpt);
    soak.moving = !cli.isSet(o.soakRestOpt);
  }
  QObject::connect(&app, &QApplication::aboutToQuit, &window, &wb::app::MainWindow::saveLayout);
  QObject::connect(&app, &QApplication::aboutToQuit, window.sessions(), &wb::app::SessionKeeper::endCleanly);
  // What the command line set up is the session's starting point, not a change.
  window.sessions()->markSaved();
  window.show();
  // A run before this one did not end cleanly and kept unsaved work: offer it back, unless
  // this run is scripted or opens a session of its own (the copy then waits for the next start).
  if (window.sessions()->hasCrashCopy() && !cli.isSet(o.shotOpt) && !cli.isSet(o.soakOpt) && sessionFile.isEmpty())
    QTimer::singleShot(0, &window, [&window] { window.sessions()->offerRestore(true); });

  if (cli.isSet(o.shotOpt)) {
    const QString file = cli.value(o.shotOpt);
    // After the window has settled (1.5 s), once the 3D view is on screen and drawn; on a
    // busy machine the view's native window can take longer to appear (at most 20 s).
    auto* poll = new QTimer(&window);
    auto waited = std::make_shared<QElapsedTimer>();
    waited->start();
    QObject::connect(poll, &QTimer::timeout, &window, [&window, file, poll, waited] {
      if (waited->elapsed() < 1500) return;
      if (!window.armView()->viewReady() && waited->elapsed() < 20000) return;
      poll->stop();
      const bool ok = window.armView()->grabWithView(&window).save(file);
      std::fprintf(ok ? stdout : stderr, ok ? "workbench: saved %s\n" : "workbench: cannot write %s\n", qPrintable(file));
      QApplication::exit(ok ? 0 : 2);
    });
    poll->start(100);
  }
  std::unique_ptr<wb::app::Soak> soakRun;
  if (cli.isSet(o.soakOpt)) {
    soakRun = std::make_unique<wb::app::Soak>(window, soak);
    QTimer::singleShot(1000, &window, [&soakRun] {
      QString error;
      if (!soakRun->start(error)) {
        std::fprintf(stderr, "workbench: --soak: %s\n", qPrintable(error));
        QApplication::exit(2);
      }
    });
  }
  return app.exec();
}
