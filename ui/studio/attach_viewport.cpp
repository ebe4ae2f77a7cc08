// SPDX-License-Identifier: MIT
// The viewport first: its core headers (oneTBB) must come before Qt defines `emit`.
#include "viewport/viewport.h"

#include <QAction>
#include <QElapsedTimer>
#include <QProgressBar>
#include <QStatusBar>
#include <memory>
#include <utility>

#include "studio/attach_viewport.h"
#include "studio/main_window.h"
#include "studio/paths_dock.h"
#include "studio/scene_dock.h"

namespace irt::studio {
namespace {

/// The status bar's line for an edit's refined frame.
QString editMessage(const EditSummary& e) {
    const QString what = e.kept
                             ? QObject::tr(
                                   "%1 of %2 interpolants invalidated, %3 re-weighted, %4 retinted "
                                   "(found in %5 ms)")
                                   .arg(e.invalidated)
                                   .arg(e.alive)
                                   .arg(e.reweighted)
                                   .arg(e.retinted)
                                   .arg(e.findMs, 0, 'f', 2)
                             : QObject::tr("interpolants rebuilt");
    return QObject::tr("Edit (%1): %2; refined frame %3 ms after the edit")
        .arg(e.kind, what)
        .arg(e.latencyMs, 0, 'f', 0);
}

}  // namespace

void attachViewport(MainWindow& window, ui::Viewport* viewport) {
    QObject::connect(&window, &MainWindow::documentChanged, viewport,
                     [viewport](std::shared_ptr<const SceneDescription> scene, bool cameraOnly) {
                         viewport->setScene(std::move(scene), cameraOnly);
                     });
    QObject::connect(&window, &MainWindow::documentReplaced, viewport,
                     [viewport](std::shared_ptr<const SceneDescription> scene) {
                         viewport->openScene(std::move(scene));
                     });
    QObject::connect(&window, &MainWindow::selectionChanged, viewport,
                     &ui::Viewport::setSelectedObject);
    // An object picked in the viewport is the tree's selection: Del, Ctrl+D and F2 act on
    // it from there too, as the Edit menu shows them; not in walk mode, whose keys steer.
    SceneDock* tree = window.sceneDock();
    for (QAction* action : {tree->duplicateAction(), tree->deleteAction(), tree->renameAction()}) {
        auto* key = new QAction(viewport);
        key->setShortcut(action->shortcut());
        key->setShortcutContext(Qt::WidgetShortcut);
        QObject::connect(key, &QAction::triggered, action, [action, viewport] {
            if (!viewport->walkMode() && action->isEnabled())
                action->trigger();
        });
        viewport->addAction(key);
    }
    QObject::connect(&window, &MainWindow::annotationSelected, viewport,
                     [viewport](const AnnotationFocus& focus) {
                         if (focus.view)
                             viewport->flyTo(*focus.view);
                         // A note on an object highlights the object; on a point, the pin.
                         viewport->setPin(focus.position);
                         if (!focus.object.isEmpty())
                             viewport->setSelectedObject(focus.object);
                     });
    QObject::connect(&window, &MainWindow::viewChosen, viewport, &ui::Viewport::flyTo);
    QObject::connect(&window, &MainWindow::texturesChangedOnDisk, viewport,
                     &ui::Viewport::rebuildScene);
    // The Camera paths panel's Play.
    PathsDock* paths = window.pathsDock();
    QObject::connect(paths, &PathsDock::playRequested, viewport, &ui::Viewport::playPath);
    QObject::connect(paths, &PathsDock::stopRequested, viewport, &ui::Viewport::stopPlayback);
    QObject::connect(viewport, &ui::Viewport::playbackStarted, paths, &PathsDock::playbackStarted);
    QObject::connect(viewport, &ui::Viewport::playbackFrame, paths, &PathsDock::playbackFrame);
    QObject::connect(viewport, &ui::Viewport::playbackEnded, paths, &PathsDock::playbackEnded);
    paths->setPlayable(true);
    QObject::connect(&window, &MainWindow::preferencesChanged, viewport,
                     [viewport](const Preferences& p) {
                         ui::ViewportSettings s = viewport->settings();
                         s.epsilon = p.epsilon;
                         s.threads = p.threads;
                         s.navigationSpeed = p.navigationSpeed;
                         s.memoryLimitBytes = std::size_t(p.memoryCapMiB) << 20;
                         s.reweightLights = p.reweightLights;
                         s.minPixels = p.minPixels;
                         viewport->setSettings(s);
                     });

    // Refining a large scene takes a second or more: the status bar shows how far the
    // frame being rendered is, until the frame at the user's ε is on screen.
    auto* progress = new QProgressBar(&window);
    progress->setRange(0, 100);
    progress->setMaximumWidth(180);
    progress->setFormat(QObject::tr("rendering %p%"));
    progress->hide();
    window.statusBar()->addPermanentWidget(progress);
    // Each pass reports its own progress; the bar goes once the refined frame is shown (or
    // the rendering stopped, or the scene cannot be built), not at the end of each pass.
    QObject::connect(viewport, &ui::Viewport::renderProgress, progress, [progress](double f) {
        progress->setValue(int(f * 100.0));
        if (f < 1.0)
            progress->show();
    });
    QObject::connect(viewport, &ui::Viewport::renderStopped, progress, &QProgressBar::hide);
    QObject::connect(viewport, &ui::Viewport::buildFailed, progress, &QProgressBar::hide);
    QObject::connect(viewport, &ui::Viewport::frameStats, progress,
                     [progress](const ui::ViewportStats& s) {
                         if (s.refined)
                             progress->hide();
                     });
    QObject::connect(viewport, &ui::Viewport::objectPicked, &window, &MainWindow::selectObject);
    QObject::connect(viewport, &ui::Viewport::message, &window, &MainWindow::logInfo);
    // A scene that cannot be built (a texture that does not decode, say) is an error the
    // user must see: a dialog the first time, the log after each edit that keeps it broken
    // (until a frame is shown again). Export has no image of it to write.
    auto failing = std::make_shared<bool>(false);  // reported since the last frame shown
    QObject::connect(
        viewport, &ui::Viewport::buildFailed, &window, [&window, failing](const QString& text) {
            window.setDisplayedImage(nullptr);
            window.statusBar()->showMessage(
                QObject::tr("Cannot render the scene (the Log says why)"));
            const QString what = QObject::tr("The viewport cannot render this scene: %1").arg(text);
            if (std::exchange(*failing, true)) {
                window.logError(what);
                return;
            }
            window.showError(QObject::tr("Cannot render the scene"),
                             what + QObject::tr("\n\nFix the scene, or undo the edit that broke it "
                                                "(Ctrl+Z), or put back a texture file that "
                                                "went: the viewport renders again once the "
                                                "scene builds (a texture file is followed on "
                                                "disk; F5 tries the build again)."));
        });
    QObject::connect(viewport, &ui::Viewport::frameStats, &window,
                     [&window, failing](const ui::ViewportStats&) {
                         if (std::exchange(*failing, false))
                             window.statusBar()->clearMessage();
                     });
    QObject::connect(
        viewport, &ui::Viewport::pixelInspected, &window, [&window](const ui::PixelReport& r) {
            window.logInfo(QStringLiteral("pixel (%1, %2): %3 %4 %5 bound %6\n%7%8")
                               .arg(r.x)
                               .arg(r.y)
                               .arg(r.object.isEmpty() ? "background" : r.object, r.path, r.reason)
                               .arg(r.bound)
                               .arg(r.cell.isEmpty() ? QString() : r.cell + "\n", r.rayTree));
        });
    // Navigation is one undo step per gesture: a drag (held still as long as it may be), a
    // flight, or a run of wheel notches or of walking with no pause longer than
    // kGesturePauseMs; a move of another kind starts a step of its own.
    auto gesture = std::make_shared<int>(0);
    auto lastMove = std::make_shared<QElapsedTimer>();
    auto fresh = std::make_shared<bool>(true);
    QObject::connect(viewport, &ui::Viewport::navigationStarted, &window,
                     [fresh] { *fresh = true; });
    QObject::connect(viewport, &ui::Viewport::cameraChanged, &window,
                     [&window, viewport, gesture, lastMove, fresh](const CameraDesc& camera) {
                         if (std::exchange(*fresh, false) || !lastMove->isValid() ||
                             (!viewport->dragging() && lastMove->elapsed() > kGesturePauseMs))
                             ++*gesture;
                         lastMove->start();
                         window.setCamera(camera, *gesture);
                     });
    QObject::connect(viewport, &ui::Viewport::frameStats, &window,
                     [&window, viewport](const ui::ViewportStats& s) {
                         RenderStats r;
                         r.renderer = s.preview         ? QObject::tr("base preview")
                                      : s.epsilon > 0.0 ? QObject::tr("interpolants")
                                                        : QObject::tr("base ray tracer");
                         r.fps = s.fps;
                         r.frameMs = s.frameMs;
                         r.width = s.width;
                         r.height = s.height;
                         r.pathFractions = {{QObject::tr("fast"), s.fast},
                                            {QObject::tr("interpolate"), s.interpolated},
                                            {QObject::tr("slow"), s.slow},
                                            {QObject::tr("background"), s.background}};
                         r.epsilon = s.epsilon;
                         r.memoryBytes = double(s.linetreeBytes);
                         r.interpolants = qint64(s.interpolantsBuilt);
                         if (s.edit) {
                             EditSummary e;
                             e.kind = s.editKind;
                             e.kept = s.editKept;
                             e.direct = s.editDirect;
                             e.findMs = s.editFindMs;
                             e.applyMs = s.editApplyMs;
                             e.alive = qint64(s.editAlive);
                             e.invalidated = qint64(s.editInvalidated);
                             e.reweighted = qint64(s.editReweighted);
                             e.retinted = qint64(s.editRetinted);
                             e.pixelsKept = qint64(s.editPixelsKept);
                             e.latencyMs = s.sinceEditMs;
                             e.refined = s.refined;
                             r.edit = e;
                             if (s.refined)
                                 window.statusBar()->showMessage(editMessage(e), 8000);
                         }
                         window.setRenderStats(r);
                         window.setDisplayedImage(viewport->shownImage());
                         if (s.refined)
                             Q_EMIT window.previewFrameShown();
                     });
    window.setViewport(viewport);
}

}  // namespace irt::studio
