// SPDX-License-Identifier: MIT
//
// The studio renders what the user asked for, through the viewport: Go to View flies the
// camera all the way, a camera typed into Camera and settings is the viewport's, an edit stopped at
// its preview shows and exports the preview, every refinement pass reports its progress, opening a
// file is no edit, and a scene that cannot be built is reported once and renders again once undone
// or fixed on disk (F5).
#include <algorithm>
#include <memory>

#include <QApplication>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QListWidget>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include "edit/scene_edits.h"
#include "studio/attach_viewport.h"
#include "studio/main_window.h"
#include "studio/settings_dock.h"
#include "studio/views_dock.h"
#include "studio/widgets.h"
#include "studio_fixture.h"
#include "viewport/view_pane.h"
#include "viewport/viewport.h"

using namespace irt;
using namespace irt::ui;
using namespace irt::studio;
using namespace irt::studio::testing;

class StudioRenderingTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
    }

    void goToViewFliesTheCameraAllTheWay() {
        // Each step of the flight becomes the document's camera and comes back to the
        // viewport as its own move: it must not stop the flight.
        Studio s(kScenes + "sphere.json");
        StudioDocument* doc = s.window.document();
        CameraDesc target = doc->description().camera;
        target.eye = target.eye + Vec3(3.0, 2.0, 1.0);
        std::string name;
        QVERIFY(doc->applyEdit(addViewPatch(doc->scene(), target, &name), "add view"));
        auto* list = s.window.viewsDock()->findChild<QListWidget*>();
        QVERIFY(list);
        list->setCurrentRow(list->count() - 1);
        auto* go = s.window.viewsDock()->findChild<QPushButton*>("goToView");
        QVERIFY(go);
        go->click();
        const auto arrived = [&](const CameraDesc& c) {
            return glm::length(c.eye - target.eye) < 1e-9 &&
                   glm::length(c.target - target.target) < 1e-9;
        };
        QTRY_VERIFY_WITH_TIMEOUT(arrived(s.viewport->camera()), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(arrived(doc->description().camera), 5000);
    }

    void twoFlightsInARowAreTwoUndoSteps() {
        // A flight is a gesture of its own, however soon after the last move it starts:
        // Ctrl+Z after two quick Go to View clicks goes back to the first view, not past it.
        Studio s(kScenes + "sphere.json");
        StudioDocument* doc = s.window.document();
        const CameraDesc start = doc->description().camera;
        CameraDesc first = start, second = start;
        first.eye = start.eye + Vec3(3.0, 2.0, 1.0);
        second.eye = start.eye + Vec3(-2.0, 1.0, 0.5);
        std::string a, b;
        QVERIFY(doc->applyEdit(addViewPatch(doc->scene(), first, &a), "add view"));
        QVERIFY(doc->applyEdit(addViewPatch(doc->scene(), second, &b), "add view"));
        const int before = doc->undoStack()->count();
        auto* list = s.window.viewsDock()->findChild<QListWidget*>();
        auto* go = s.window.viewsDock()->findChild<QPushButton*>("goToView");
        QVERIFY(list && go);
        const auto at = [](const CameraDesc& c, const CameraDesc& v) {
            return glm::length(c.eye - v.eye) < 1e-9;
        };
        list->setCurrentRow(list->count() - 2);
        go->click();
        QTRY_VERIFY_WITH_TIMEOUT(at(doc->description().camera, first), 5000);
        list->setCurrentRow(list->count() - 1);
        go->click();  // well within kGesturePauseMs of the first flight's last step
        QTRY_VERIFY_WITH_TIMEOUT(at(doc->description().camera, second), 5000);
        QCOMPARE(doc->undoStack()->count(), before + 2);
        doc->undoStack()->undo();
        QVERIFY(at(doc->description().camera, first));
    }

    void aDragIsOneStepHoweverLongItPausesAndTheWheelAfterItAnother() {
        // Only a press or a flight began a step: a drag held still for a second became two
        // steps, and a wheel notch soon after a drag joined the drag's (the UX review).
        Studio s(kScenes + "sphere.json");
        StudioDocument* doc = s.window.document();
        auto* pane = s.viewport->findChild<ViewPane*>("viewportMainPane");
        QVERIFY(pane);
        const int before = doc->undoStack()->count();
        const QPoint p0 = pane->rect().center();
        QTest::mousePress(pane, Qt::LeftButton, {}, p0);
        for (int k = 1; k <= 3; ++k) QTest::mouseMove(pane, p0 + QPoint(5 * k, 0));
        QTest::qWait(kGesturePauseMs + 300);  // held still
        for (int k = 4; k <= 6; ++k) QTest::mouseMove(pane, p0 + QPoint(5 * k, 0));
        QTest::mouseRelease(pane, Qt::LeftButton, {}, p0 + QPoint(30, 0));
        QCOMPARE(doc->undoStack()->count(), before + 1);
        // A wheel notch at once: a step of its own, and the next notch joins it.
        for (int k = 0; k < 2; ++k) {
            QWheelEvent e(QPointF(p0), pane->mapToGlobal(QPointF(p0)), QPoint(), QPoint(0, 120),
                          Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
            QApplication::sendEvent(pane, &e);
        }
        QCOMPARE(doc->undoStack()->count(), before + 2);
        const CameraDesc dragged = [&] {
            doc->undoStack()->undo();
            return doc->description().camera;
        }();
        doc->undoStack()->undo();
        QVERIFY(!(doc->description().camera == dragged));
    }

    void theObjectKeysActOnAnObjectPickedInTheViewport() {
        // A click in the viewport picks an object and takes the focus; Ctrl+D and Del, as
        // the Edit menu shows them, act on it from there.
        Studio s(kScenes + "sphere.json");
        StudioDocument* doc = s.window.document();
        QVERIFY(s.window.selectObject("ball"));
        QApplication::setActiveWindow(&s.window);
        s.viewport->setFocus(Qt::MouseFocusReason);
        QTRY_VERIFY(s.viewport->hasFocus());
        QTest::keyClick(s.viewport, Qt::Key_D, Qt::ControlModifier);
        QCOMPARE(doc->description().objects.size(), std::size_t(2));
        QCOMPARE(doc->description().objects[1].name, std::string("ball_copy"));
        s.viewport->setFocus(Qt::MouseFocusReason);
        QTRY_VERIFY(s.viewport->hasFocus());
        QTest::keyClick(s.viewport, Qt::Key_Delete);  // the copy, selected since it was made
        QCOMPARE(doc->description().objects.size(), std::size_t(1));
        QCOMPARE(doc->description().objects[0].name, std::string("ball"));
        // In walk mode the keys steer: Ctrl+D duplicates nothing.
        QVERIFY(s.window.selectObject("ball"));
        s.viewport->setWalkMode(true);
        s.viewport->setFocus(Qt::MouseFocusReason);
        QTRY_VERIFY(s.viewport->hasFocus());
        QTest::keyClick(s.viewport, Qt::Key_D, Qt::ControlModifier);
        QCOMPARE(doc->description().objects.size(), std::size_t(1));
        s.viewport->setWalkMode(false);
    }

    void aCameraTypedIntoTheSettingsMovesTheViewport() {
        Studio s(kScenes + "sphere.json");
        QVERIFY(s.settle());
        SettingsDock* dock = s.window.settingsDock();
        const int from = int(s.stats->count());
        dock->fov()->setValue(25.0);
        dock->eye()->findChildren<QDoubleSpinBox*>().at(0)->setValue(1.5);
        const CameraDesc wanted = s.window.document()->description().camera;
        QCOMPARE(wanted.fovYDeg, 25.0);
        QCOMPARE(wanted.eye.x, 1.5);
        QTRY_VERIFY_WITH_TIMEOUT(s.viewport->camera() == wanted, 5000);
        // And it renders from there (a camera edit keeps the scene the frames refer to).
        std::vector<ViewportStats> seen;
        QVERIFY(waitRefined(
            *s.stats, from,
            [&](const ViewportStats&) {
                const FramePtr f = s.viewport->latestFullFrame();
                return f && f->camera == wanted;
            },
            &seen));
    }

    void anEditStoppedAtItsPreviewExportsThePreview() {
        // Esc once the edit's preview shows: the image on screen, and exported, is of the
        // edited scene, not the last full frame from before the edit. (The museum: its
        // frames at ε after an edit that keeps nothing take long enough for the preview to
        // come first.)
        Studio s(kScenes + "museum.json");
        QVERIFY(s.settle());
        const Image before = s.viewport->currentImage();
        QObject::connect(s.viewport, &Viewport::frameStats, s.viewport,
                         [&](const ViewportStats& st) {
                             if (st.preview)
                                 s.viewport->stopRendering();
                         });
        StudioDocument* doc = s.window.document();
        QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/settings/ambient", vec3Json(Vec3(0.6))),
                               "bright ambient"));
        QTRY_VERIFY_WITH_TIMEOUT(s.viewport->currentImage().pixels() != before.pixels(), 5000);
        QTest::qWait(500);  // nothing after the stop brings the old frame back
        QVERIFY(s.viewport->currentImage().pixels() != before.pixels());
    }

    void everyPassReportsItsProgressAndTheBarGoesAtTheEnd() {
        // F5 on the museum refines in passes (ε·4, ε·2, ε): each reports its own way from 0
        // to 1, and the status bar's progress goes only once the frame at ε is shown.
        Studio s(kScenes + "museum.json");
        QVERIFY(s.settle());
        std::vector<double> seen;
        QObject::connect(s.viewport, &Viewport::renderProgress, s.viewport,
                         [&](double f) { seen.push_back(f); });
        const int from = int(s.stats->count());
        s.viewport->renderAgain();
        QVERIFY(s.settle(from));
        const auto first = std::find(seen.begin(), seen.end(), 1.0);
        QVERIFY(first != seen.end());
        QVERIFY(std::any_of(first, seen.end(), [](double f) { return f < 1.0; }));
        auto* bar = s.window.statusBar()->findChild<QProgressBar*>();
        QVERIFY(bar);
        QVERIFY(!bar->isVisible());
    }

    void aSceneWhoseTreesNeverEndStopsWhenAsked() {
        // Glass in glass around the eye at max_depth 40, 2^41 rays a pixel: the cancel came
        // only between tiles, so after an undo to a shallow depth the viewport never rendered
        // again, and closing the window hung (the UX review).
        auto s = std::make_unique<Studio>(
            QStringLiteral(IRT_SOURCE_DIR "/tests/data/good_scenes/nested_glass_deep.json"));
        QTest::qWait(300);  // the first frame is deep in its trees
        StudioDocument* doc = s->window.document();
        const int from = int(s->stats->count());
        QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/settings/max_depth", 3), "shallow"));
        QVERIFY(s->settle(from));
        // Deep again, and the window goes while it renders: its render thread must stop.
        QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/settings/max_depth", 40), "deep"));
        QTest::qWait(300);
        s.reset();
    }

    void openingAFileIsNoEdit() {
        // The window's first document (an empty one) is replaced by the file, then by
        // another file: neither is an edit of the one before, so no frame reports one and
        // the status bar says nothing of an edit.
        Studio studio(kScenes + "sphere.json");
        QVERIFY(studio.settle());
        QString error;
        const int from = int(studio.stats->count());
        QVERIFY2(studio.window.document()->open(kScenes + "shadows.json", &error),
                 qPrintable(error));
        QVERIFY(studio.settle(from));
        QVERIFY(studio.stats->count() > from);
        for (int k = 0; k < studio.stats->count(); ++k)
            QVERIFY2(!studio.stats->at(k).at(0).value<ViewportStats>().edit,
                     "opening a file was reported as an edit");
        const QString status = studio.window.statusBar()->currentMessage();
        QVERIFY2(!status.startsWith("Edit ("), qPrintable(status));
    }

    void aSceneThatCannotBuildIsReportedOnceAndUndoRendersAgain() {
        // An object beyond the coordinates irt traces passes the loader (and so applyEdit);
        // only building the scene on the render thread finds it. The viewport once logged an
        // info line for it, kept showing the old image, and rebuilt on every camera move.
        Studio studio(kScenes + "sphere.json");
        QVERIFY(studio.settle());
        StudioDocument* doc = studio.window.document();
        QSignalSpy failed(studio.viewport, &Viewport::buildFailed);
        QVERIFY(doc->applyEdit(
            setValuePatch(doc->json(), "/objects/0/center", vec3Json(Vec3(0.0, 0.0, -1e17))),
            "Center"));
        QVERIFY(failed.wait(30000));
        const QString text = failed.at(0).at(0).toString();
        QVERIFY2(text.contains("objects[0]") && text.contains("beyond the 1e15"), qPrintable(text));
        QMessageBox* box = nullptr;
        QTRY_VERIFY((box = studio.window.findChild<QMessageBox*>("errorBox")));
        QVERIFY2(box->text().contains("beyond the 1e15"), qPrintable(box->text()));
        QCOMPARE(closeErrorBoxes(studio.window), 1);
        QVERIFY(!studio.viewport->latestFullFrame());  // the old scene's image is gone
        QCOMPARE(studio.viewport->currentImage().width(), 0);
        auto* pane = studio.viewport->findChild<ViewPane*>("viewportMainPane");
        QVERIFY(pane && pane->content().caption.startsWith("cannot render this scene"));
        QVERIFY(studio.window.statusBar()->currentMessage().startsWith("Cannot render"));
        QVERIFY(!studio.window.exportImage(QDir::temp().filePath("irt-unbuildable-export.png")));
        QCOMPARE(closeErrorBoxes(studio.window), 1);  // "No image has been rendered yet."

        // Moving the camera neither retries the build nor reports it again.
        const int framesBefore = int(studio.stats->count());
        QVERIFY(studio.window.setCamera([&] {
            CameraDesc c = doc->description().camera;
            c.fovYDeg = 30.0;
            return c;
        }()));
        QTest::qWait(1500);
        QCOMPARE(failed.count(), 1);
        QCOMPARE(int(studio.stats->count()), framesBefore);
        QCOMPARE(closeErrorBoxes(studio.window), 0);

        // Undoing the camera and the edit renders the scene again.
        doc->undoStack()->undo();
        doc->undoStack()->undo();
        QVERIFY(doc->json()["objects"][0]["center"] == Json::array({0.0, 0.0, 0.0}));
        QVERIFY(studio.settle(framesBefore));
        QCOMPARE(failed.count(), 1);
        QVERIFY(!pane->content().caption.startsWith("cannot render"));
        QVERIFY(!studio.window.statusBar()->currentMessage().startsWith("Cannot render"));
    }

    void aTextureFixedOnDiskRendersOnF5() {
        // A texture file that does not decode: the scene loads, and only the build fails.
        // Replacing the file on disk and pressing F5 must try again.
        QTemporaryDir dir;
        QVERIFY(QDir().mkpath(dir.filePath("textures")));
        const QString texture = dir.filePath("textures/t.png");
        {
            QFile f(texture);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("not an image");
        }
        const QString scene = dir.filePath("s.json");
        {
            QFile f(scene);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"format": "irt-scene", "version": 1,
                "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov_y_deg": 40},
                "textures": {"t": {"file": "textures/t.png"}},
                "materials": {"m": {"texture": "t"}},
                "lights": [{"name": "key", "type": "point", "position": [2, 3, 4], "color": [1, 1, 1]}],
                "objects": [{"type": "sphere", "material": "m", "center": [0, 0, 0], "radius": 1}]})");
        }
        Studio studio(scene);
        QSignalSpy failed(studio.viewport, &Viewport::buildFailed);
        QVERIFY(failed.wait(30000));
        QVERIFY2(failed.at(0).at(0).toString().contains("textures.t.file"),
                 qPrintable(failed.at(0).at(0).toString()));
        QTRY_VERIFY(studio.window.findChild<QMessageBox*>("errorBox"));
        QCOMPARE(closeErrorBoxes(studio.window), 1);
        QVERIFY(QFile::remove(texture));
        QVERIFY(QFile::copy(kScenes + "textures/wood.png", texture));
        studio.viewport->renderAgain();
        QVERIFY(studio.settle());
        QCOMPARE(failed.count(), 1);
    }
};

QTEST_MAIN(StudioRenderingTest)
#include "studio_rendering_test.moc"
