// SPDX-License-Identifier: MIT
//
// irt-studio: opens the main window, optionally on a scene file. `--screenshot FILE`
// waits for the first rendered frame, saves a grab of the window and quits (for
// tools/studio-screenshots.sh). Without a display it says so and exits non-zero.
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>

#include "studio/main_window.h"

int main(int argc, char** argv) {
    if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") &&
        qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
        std::fprintf(stderr,
                     "irt-studio: no display (DISPLAY, WAYLAND_DISPLAY and QT_QPA_PLATFORM are "
                     "unset).\nRun it on a desktop, under xvfb-run, or render headless with "
                     "`irt render scenes/museum.json -o museum.png`.\n");
        return 2;
    }
    QApplication app(argc, argv);
    QApplication::setOrganizationName("irt");
    QApplication::setApplicationName("irt-studio");

    QCommandLineParser parser;
    parser.setApplicationDescription("The irt workstation: edit scenes, watch them ray-traced.");
    parser.addHelpOption();
    QCommandLineOption screenshot("screenshot", "Save a grab of the window to FILE and quit.",
                                  "FILE");
    parser.addOption(screenshot);
    parser.addPositionalArgument("scene", "A scene file to open.", "[scene]");
    parser.process(app);

    irt::studio::MainWindow window;
    window.show();
    bool shooting = parser.isSet(screenshot);
    if (!shooting)
        window.offerRecovery();
    const QStringList args = parser.positionalArguments();
    if (!args.isEmpty() && !window.openFile(args.first(), false) && shooting) {
        std::fprintf(stderr, "irt-studio: cannot open %s\n", qPrintable(args.first()));
        return 1;
    }
    if (shooting) {
        QString file = parser.value(screenshot);
        int status = 1;
        auto shoot = [&] {
            status = window.grab().save(file) ? 0 : 1;
            if (status != 0)
                std::fprintf(stderr, "irt-studio: cannot write %s\n", qPrintable(file));
            app.exit(status);
        };
        // Grab once the scene (not the empty start-up scene) has a frame on screen.
        QObject::connect(&window, &irt::studio::MainWindow::previewFrameShown, &app,
                         [&] { QTimer::singleShot(300, &app, shoot); });
        QTimer::singleShot(120000, &app, [&] {
            std::fprintf(stderr, "irt-studio: no frame within 120 s\n");
            app.exit(1);
        });
        return app.exec();
    }
    return app.exec();
}
