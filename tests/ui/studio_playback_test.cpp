// SPDX-License-Identifier: MIT
//
// Playing a camera path in the studio (the Camera paths panel's Play): every frame is the
// path's camera at its time, rendered at the user's ε and exact to it against a fresh base
// render; later frames reproject the one before (the fast path); playing makes no edit and
// ends back at the scene's camera. Esc, the panel's Stop and walk mode end it there too, a
// navigation ends it where it is and moves on from the frame on screen, an edit meanwhile
// (of the path itself too) shows in the frames that follow, a scene that stops building
// ends it back at the scene's camera, and without a viewport Play is disabled.
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QUndoStack>

#include "edit/scene_edits.h"
#include "gl/id_buffer.h"
#include "render/camera_path.h"
#include "studio/document.h"
#include "studio/log_dock.h"
#include "studio/paths_dock.h"
#include "studio_fixture.h"
#include "viewport/view_pane.h"

using namespace irt;
using namespace irt::studio;
using namespace irt::studio::testing;

namespace {

const QString kWalk = kScenes + "occluder_walk.json";

/// Each frame a playback showed, in order, as the viewport held it when it said so.
struct Played {
    std::vector<FramePtr> frames;
    std::vector<int> numbers;
    QSignalSpy ended;

    explicit Played(ui::Viewport* viewport) : ended(viewport, &ui::Viewport::playbackEnded) {
        QObject::connect(viewport, &ui::Viewport::playbackFrame, viewport,
                         [this, viewport](int frame, int) {
                             frames.push_back(viewport->latestFullFrame());
                             numbers.push_back(frame);
                         });
    }
    bool waitForFrames(size_t n) {
        QElapsedTimer t;
        t.start();
        while (frames.size() < n && t.elapsed() < 120000) QTest::qWait(20);
        return frames.size() >= n;
    }
};

/// Selects the scene's first path and plays it in `frames` frames through the panel.
void play(Studio& s, int frames) {
    PathsDock* dock = s.window.pathsDock();
    dock->paths()->setCurrentRow(0);
    dock->playFrames()->setValue(frames);
    QVERIFY(dock->playButton()->isEnabled());
    QCOMPARE(dock->playButton()->text(), QString("Play"));
    dock->playButton()->click();
    QVERIFY(s.viewport->playing());
    QCOMPARE(dock->playButton()->text(), QString("Stop"));
}

}  // namespace

class StudioPlaybackTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void everyFramePlayedIsThePathsCameraExactToEpsilonAndNothingIsEdited() {
        Studio s(kWalk);
        QVERIFY(s.settle());
        StudioDocument* doc = s.window.document();
        const int steps = doc->undoStack()->count();
        const SceneDescription scene = doc->description();
        const PathDesc path = scene.paths.at(0);
        // The frame count offered is one per keyframe unit, as `irt walk` renders.
        s.window.pathsDock()->paths()->setCurrentRow(0);
        QCOMPARE(s.window.pathsDock()->playFrames()->value(), defaultFrameCount(path));

        Played played(s.viewport);
        constexpr int kFrames = 5;
        play(s, kFrames);
        QVERIFY(played.ended.wait(120000));
        QCOMPARE(int(played.frames.size()), kFrames);
        const bool gl = [] {
            std::string why;
            return createHeadlessIdRasterizer(&why) != nullptr;
        }();
        for (int k = 0; k < kFrames; ++k) {
            const ui::ViewportFrame& f = *played.frames[size_t(k)];
            QCOMPARE(played.numbers[size_t(k)], k + 1);
            QCOMPARE(f.camera, cameraOnPath(path, scene.camera, pathTime(path, k, kFrames)));
            QVERIFY(!f.preview);
            QCOMPARE(f.mode, ui::RenderMode::Interp);
            QCOMPARE(f.epsilon, s.viewport->settings().epsilon);
            const VerifyResult v = againstFreshBase(f, scene);
            QVERIFY2(
                v.violations == 0,
                qPrintable(QString("frame %1: %2 pixels beyond ε").arg(k + 1).arg(v.violations)));
            // Each frame after the first reprojects the one before it.
            if (gl && k > 0)
                QVERIFY2(f.frame.paths[size_t(PixelPath::Fast)] > 0,
                         qPrintable(QString("frame %1 has no fast-path pixel").arg(k + 1)));
        }
        // No edit, and the view is back at the scene's camera.
        QVERIFY(!s.viewport->playing());
        QCOMPARE(doc->undoStack()->count(), steps);
        QVERIFY(!doc->isModified());
        QCOMPARE(doc->description().camera, scene.camera);
        QCOMPARE(s.viewport->camera(), scene.camera);
        QCOMPARE(s.window.pathsDock()->playButton()->text(), QString("Play"));
        QVERIFY(s.window.logDock()->toPlainText().contains("played path 'back': 5 frames at "));
    }

    void escStopsThePlaybackAndTheViewGoesBackToTheCamera() {
        Studio s(kWalk);
        QVERIFY(s.settle());
        const CameraDesc camera = s.window.document()->description().camera;
        Played played(s.viewport);
        play(s, 400);
        QVERIFY(played.waitForFrames(2));
        QTest::keyClick(s.viewport, Qt::Key_Escape);
        QCOMPARE(played.ended.count(), 1);
        QVERIFY(!s.viewport->playing());
        QCOMPARE(s.viewport->camera(), camera);
        QVERIFY(
            s.window.logDock()->toPlainText().contains("playback of path 'back' stopped after"));
        QVERIFY(!s.window.document()->isModified());
        // The view renders the scene's camera again, refined as after any camera move; the
        // frame that was on its way when Esc came is not shown.
        QVERIFY(s.settle(int(s.stats->count())));
        QCOMPARE(s.viewport->latestFullFrame()->camera, camera);

        // Space in the paths list plays, and the panel's Stop stops.
        PathsDock* dock = s.window.pathsDock();
        dock->paths()->setFocus();
        QTest::keyClick(dock->paths(), Qt::Key_Space);
        QVERIFY(s.viewport->playing());
        QVERIFY(played.waitForFrames(played.frames.size() + 2));
        QVERIFY(dock->findChild<QLabel*>("playState")->text().startsWith("back: frame "));
        dock->playButton()->click();
        QCOMPARE(played.ended.count(), 2);
        QVERIFY(!s.viewport->playing());
        QCOMPARE(s.viewport->camera(), camera);
        QCOMPARE(dock->playButton()->text(), QString("Play"));

        // Walk mode starts from the scene's camera too.
        play(s, 400);
        QVERIFY(played.waitForFrames(played.frames.size() + 2));
        QTest::keyClick(s.viewport, Qt::Key_F);
        QVERIFY(s.viewport->walkMode());
        QCOMPARE(played.ended.count(), 3);
        QCOMPARE(s.viewport->camera(), camera);
        QTest::keyClick(s.viewport, Qt::Key_Escape);
        QVERIFY(!s.viewport->walkMode());
        QVERIFY(!s.window.document()->isModified());
    }

    void aSceneThatStopsBuildingEndsThePlaybackAtTheScenesCamera() {
        Studio s(kWalk);
        QVERIFY(s.settle());
        StudioDocument* doc = s.window.document();
        const CameraDesc camera = doc->description().camera;
        Played played(s.viewport);
        play(s, 400);
        QVERIFY(played.waitForFrames(3));
        // A sphere beyond the coordinates irt traces loads, but its scene cannot be built.
        QSignalSpy failed(s.viewport, &ui::Viewport::buildFailed);
        QVERIFY(doc->applyEdit(
            setValuePatch(doc->json(), "/objects/1/center", vec3Json(Vec3(0.0, 0.0, -1e17))),
            "far away"));
        QVERIFY(failed.wait(60000));
        closeErrorBoxes(s.window);
        QVERIFY(!s.viewport->playing());
        QCOMPARE(played.ended.count(), 1);
        QCOMPARE(s.viewport->camera(), camera);
        // Undone, the scene renders again, from its camera.
        const int from = int(s.stats->count());
        doc->undoStack()->undo();
        QVERIFY(s.settle(from));
        QCOMPARE(s.viewport->latestFullFrame()->camera, camera);
    }

    void aNavigationEndsThePlaybackWhereItIs() {
        Studio s(kWalk);
        QVERIFY(s.settle());
        const int steps = s.window.document()->undoStack()->count();
        Played played(s.viewport);
        play(s, 400);
        QVERIFY(played.waitForFrames(3));
        // The view is the frame on screen, not the one being rendered.
        const CameraDesc shown = s.viewport->latestFullFrame()->camera;
        QCOMPARE(s.viewport->camera(), shown);
        QVERIFY(!(shown == s.window.document()->description().camera));
        // An orbit from the frame on screen: the playback ends and the move starts there.
        auto* pane = s.viewport->findChild<ui::ViewPane*>("viewportMainPane");
        QVERIFY(pane);
        const QPoint p0 = pane->rect().center();
        QTest::mousePress(pane, Qt::LeftButton, {}, p0);
        for (int k = 1; k <= 3; ++k) QTest::mouseMove(pane, p0 + QPoint(5 * k, 0));
        QTest::mouseRelease(pane, Qt::LeftButton, {}, p0 + QPoint(15, 0));
        QCOMPARE(played.ended.count(), 1);
        QVERIFY(!s.viewport->playing());
        QVERIFY(s.window.logDock()->toPlainText().contains("ended by a camera move"));
        // The orbit is the user's: one camera step, from the frame that was shown.
        const CameraDesc moved = s.window.document()->description().camera;
        QCOMPARE(s.viewport->camera(), moved);
        QCOMPARE(s.window.document()->undoStack()->count(), steps + 1);
        QVERIFY(glm::length(moved.target - shown.target) < 1e-9);
    }

    void anEditWhilePlayingShowsInTheFramesThatFollow() {
        Studio s(kWalk);
        QVERIFY(s.settle());
        StudioDocument* doc = s.window.document();
        Played played(s.viewport);
        constexpr int kFrames = 8;
        play(s, kFrames);
        QVERIFY(played.waitForFrames(2));
        const std::string material = doc->description().materials.begin()->first;
        QVERIFY(doc->applyEdit(
            setValuePatch(doc->json(), "/materials/" + material + "/diffuse", Json{0.9, 0.1, 0.1}),
            "tint"));
        // The path itself, too: its last keyframe moves back 2 units.
        QVERIFY(doc->applyEdit(
            setValuePatch(doc->json(), "/paths/0/keyframes/1/eye", vec3Json(Vec3(0.0, 3.0, 12.0))),
            "path"));
        const auto edited = doc->snapshot();
        QVERIFY(played.ended.wait(120000));
        QCOMPARE(int(played.frames.size()), kFrames);
        // The last frames show the edited scene and path, each still exact to ε.
        const ui::ViewportFrame& last = *played.frames.back();
        QCOMPARE(&last.state->description(), edited.get());
        const PathDesc& path = edited->paths.at(0);
        QCOMPARE(last.camera,
                 cameraOnPath(path, edited->camera, pathTime(path, kFrames - 1, kFrames)));
        const VerifyResult v = againstFreshBase(last, *edited);
        QCOMPARE(v.violations, std::uint64_t(0));
        QCOMPARE(s.viewport->camera(), doc->description().camera);
    }

    void playIsDisabledWithoutAViewport() {
        MainWindow window;
        QVERIFY(window.openFile(kWalk, false));
        PathsDock* dock = window.pathsDock();
        dock->paths()->setCurrentRow(0);
        QVERIFY(!dock->playButton()->isEnabled());
        QVERIFY(dock->playButton()->toolTip().contains("needs the viewport"));
    }
};

QTEST_MAIN(StudioPlaybackTest)
#include "studio_playback_test.moc"
