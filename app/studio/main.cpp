// SPDX-License-Identifier: MIT
//
// irt-studio: opens the main window with its ray-traced viewport, optionally on a scene
// file. `--screenshot FILE` waits until the viewport shows the frame refined to ε with
// nothing more rendering, saves a grab of the window and quits (for
// tools/studio-screenshots.sh); `--debug-view NAME` and `--side-by-side` pick what the
// viewport shows first. Without a display it says so and exits non-zero.
#include "util/vector_state.h"
#include "viewport/view_pane.h"
#include "viewport/viewport.h"  // before Qt's keywords: its core headers include oneTBB

#include <oneapi/tbb/global_control.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QImageWriter>
#include <QPainter>
#include <QSaveFile>
#include <QTimer>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "studio/attach_viewport.h"
#include "studio/main_window.h"
#include "studio/preferences.h"
#include "studio/termination.h"
#include "util/allocator.h"

namespace {

QtMessageHandler qtHandler = nullptr;

/// While QApplication starts: Qt ends the process with qFatal (an abort, a core dump) when
/// no platform plugin starts, as with a DISPLAY that cannot be reached or an unknown
/// QT_QPA_PLATFORM. That is bad input, not a crash: say so and exit with status 2.
void platformStartHandler(QtMsgType type, const QMessageLogContext& context, const QString& text) {
    if (type != QtFatalMsg) {
        if (qtHandler)
            qtHandler(type, context, text);
        else
            std::fprintf(stderr, "%s\n", qPrintable(qFormatLogMessage(type, context, text)));
        return;
    }
    const QByteArray display = qgetenv("DISPLAY"), platform = qgetenv("QT_QPA_PLATFORM");
    std::fprintf(stderr,
                 "irt-studio: cannot open a window (DISPLAY=%s, QT_QPA_PLATFORM=%s): %s\nRun it "
                 "on a desktop, under xvfb-run, or render headless with `irt render "
                 "scenes/museum.json --out museum.png`.\n",
                 display.isEmpty() ? "(unset)" : display.constData(),
                 platform.isEmpty() ? "(unset)" : platform.constData(), qPrintable(text));
    std::fflush(stderr);
    std::_Exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    irt::keepFreedFrameMemory();
    if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") &&
        qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
        std::fprintf(stderr,
                     "irt-studio: no display (DISPLAY, WAYLAND_DISPLAY and QT_QPA_PLATFORM are "
                     "unset).\nRun it on a desktop, under xvfb-run, or render headless with "
                     "`irt render scenes/museum.json --out museum.png`.\n");
        return 2;
    }
    qtHandler = qInstallMessageHandler(platformStartHandler);
    QApplication app(argc, argv);
    // Qt's start leaves the AVX upper state in use on this thread, which slows every SSE
    // instruction after it here and in each thread started from here (util/vector_state.h).
    irt::clearUpperVectorState();
    qInstallMessageHandler(qtHandler);  // a later qFatal is a bug, and aborts as usual
    // The Preferences offer more render threads than cores; oneTBB caps every arena at the
    // cores (with a warning) unless the process raises its limit.
    const tbb::global_control threadLimit(tbb::global_control::max_allowed_parallelism,
                                          std::size_t(irt::studio::Preferences::maxThreads()));
    QApplication::setOrganizationName("irt");
    QApplication::setApplicationName("irt-studio");

    QCommandLineParser parser;
    parser.setApplicationDescription("The irt workstation: edit scenes, watch them ray-traced.");
    parser.addHelpOption();
    QCommandLineOption screenshot("screenshot", "Save a grab of the window to FILE and quit.",
                                  "FILE");
    parser.addOption(screenshot);
    QCommandLineOption debugView(
        "debug-view",
        "Start with a debug view: paths, error, bound, reprojection, spans, linetree or none.",
        "NAME");
    parser.addOption(debugView);
    QCommandLineOption sideBySide("side-by-side", "Show the debug view next to the image.");
    parser.addOption(sideBySide);
    QCommandLineOption select("select", "Select the object NAME once the scene is open.", "NAME");
    parser.addOption(select);
    parser.addPositionalArgument("scene", "A scene file to open.", "[scene]");
    // Bad flags are bad input, status 2 as everywhere (QCommandLineParser::process exits 1).
    if (!parser.parse(app.arguments())) {
        std::fprintf(stderr, "irt-studio: %s (run 'irt-studio --help' for usage)\n",
                     qPrintable(parser.errorText()));
        return 2;
    }
    if (parser.isSet("help"))
        parser.showHelp(0);

    using irt::ui::DebugView;
    const std::pair<const char*, DebugView> views[] = {{"none", DebugView::None},
                                                       {"paths", DebugView::Paths},
                                                       {"error", DebugView::Error},
                                                       {"bound", DebugView::Bound},
                                                       {"reprojection", DebugView::Reprojection},
                                                       {"spans", DebugView::Spans},
                                                       {"linetree", DebugView::Linetree}};
    DebugView initialView = DebugView::None;
    if (parser.isSet(debugView)) {
        const QString name = parser.value(debugView);
        bool known = false;
        for (const auto& [n, v] : views)
            if (name == n) {
                initialView = v;
                known = true;
            }
        if (!known) {
            std::fprintf(stderr,
                         "irt-studio: --debug-view: unknown view '%s' (paths, error, bound, "
                         "reprojection, spans, linetree or none)\n",
                         qPrintable(name));
            return 2;
        }
    }

    if (parser.isSet(screenshot)) {
        // A folder that is not there is bad input: said before anything renders.
        // So is a name without an image type, and a device or pipe (opening a pipe would
        // wait for a reader for ever).
        const QString name = parser.value(screenshot);
        const QFileInfo target(name);
        const QByteArray type = target.suffix().toLower().toLatin1();
        const char* why = nullptr;
        if (name.isEmpty())
            why = "the name is empty";
        else if (target.isDir())
            why = "it is a folder";
        else if (!target.absoluteDir().exists())
            why = "its folder does not exist";
        else if (target.exists() && !target.isFile())
            why = "it is not a regular file (a device, pipe or socket is never replaced)";
        else if (!QImageWriter::supportedImageFormats().contains(type))
            why = "its extension names no image type the studio writes (use .png or .jpg)";
        if (why) {
            std::fprintf(stderr, "irt-studio: --screenshot: cannot write '%s': %s\n",
                         qPrintable(name), why);
            return 2;
        }
    }

    irt::studio::MainWindow window;
    const irt::studio::TerminationWatcher termination(window);  // SIGTERM: keep unsaved work
    auto* viewport = new irt::ui::Viewport;
    irt::studio::attachViewport(window, viewport);
    viewport->setSideBySide(parser.isSet(sideBySide));
    viewport->setDebugView(initialView);
    window.show();
    bool shooting = parser.isSet(screenshot);
    const bool recovered = !shooting && window.offerRecovery();
    const QStringList args = parser.positionalArguments();
    QString lastError;  // what the window reported, for a screenshot that cannot go on
    QObject::connect(&window, &irt::studio::MainWindow::errorLogged, &app,
                     [&lastError](const QString& text) { lastError = text; });
    if (!args.isEmpty() && !window.openOnStart(args.first(), recovered) && shooting) {
        std::fprintf(stderr, "irt-studio: cannot open %s: %s\n", qPrintable(args.first()),
                     qPrintable(lastError));
        return 2;
    }
    // A signal while a dialog ran, or before the event loop: app.exec() would not see it.
    if (termination.status() != 0)
        return termination.status();
    if (parser.isSet(select) && !window.selectObject(parser.value(select))) {
        std::fprintf(stderr, "irt-studio: --select: no object is called '%s'%s%s\n",
                     qPrintable(parser.value(select)), args.isEmpty() ? "" : " in ",
                     args.isEmpty() ? "" : qPrintable(args.first()));
        return 2;
    }
    if (shooting) {
        QString file = parser.value(screenshot);
        int status = 1;
        auto shoot = [&] {
            // The window, with each pane as the pane grabs itself: QWidget::grab() leaves
            // out the caption and legend an OpenGL pane draws with QPainter.
            QPixmap shot = window.grab();
            {
                QPainter p(&shot);
                for (irt::ui::ViewPane* pane : window.findChildren<irt::ui::ViewPane*>())
                    if (pane->isVisible() && pane->usesOpenGl())
                        p.drawImage(pane->mapTo(&window, QPoint(0, 0)), pane->grabPane());
            }
            // Whole or not at all: an existing file is replaced only by a complete image.
            QSaveFile out(file);
            QImageWriter writer(&out, QFileInfo(file).suffix().toLower().toLatin1());
            const bool written =
                out.open(QIODevice::WriteOnly) && writer.write(shot.toImage()) && out.commit();
            status = written ? 0 : 1;
            if (!written)
                std::fprintf(
                    stderr, "irt-studio: cannot write %s: %s\n", qPrintable(file),
                    qPrintable(out.error() != QFileDevice::NoError ? out.errorString()
                                                                   : writer.errorString()));
            app.exit(status);
        };
        // Grab once the scene (not the empty start-up scene) has a refined frame on screen
        // and nothing renders after it: a pane that changed size once the window was shown
        // (a side-by-side view, a window manager's resize) renders again from its preview.
        auto settle = std::make_shared<QTimer>();
        settle->setSingleShot(true);
        settle->setInterval(300);
        QObject::connect(settle.get(), &QTimer::timeout, &app, [&, viewport] {
            if (viewport->upToDate())
                shoot();
            else
                settle->start();  // a refinement, or the error view's base frame, still runs
        });
        QObject::connect(&window, &irt::studio::MainWindow::previewFrameShown, &app,
                         [settle] { settle->start(); });
        // A scene that cannot be built never shows a frame: say why at once.
        QObject::connect(viewport, &irt::ui::Viewport::buildFailed, &app, [&](const QString& why) {
            std::fprintf(stderr, "irt-studio: cannot render the scene: %s\n", qPrintable(why));
            app.exit(1);
        });
        QTimer::singleShot(120000, &app, [&] {
            std::fprintf(stderr, "irt-studio: no frame within 120 s\n");
            app.exit(1);
        });
        return app.exec();
    }
    return app.exec();
}
