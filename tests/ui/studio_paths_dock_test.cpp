// SPDX-License-Identifier: MIT
//
// The Camera paths panel: a path made from camera moves is saved as `irt walk` reads it,
// each step undoable; a frame out of order and the last keyframe's delete are refused and
// said; a path renamed in place and a keyframe updated to the camera land in the scene; Go
// to looks through a keyframe.
#include <QDoubleSpinBox>
#include <QListWidget>
#include <QPushButton>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include "scene/load.h"
#include "studio/document.h"
#include "studio/log_dock.h"
#include "studio/main_window.h"
#include "studio/paths_dock.h"

using namespace irt;
using namespace irt::studio;

namespace {

const QString kSphere = QStringLiteral(IRT_SOURCE_DIR "/scenes/sphere.json");

/// Moves the scene's camera by `by`, as a navigation in the viewport does.
bool moveCamera(MainWindow& window, const Vec3& by) {
    CameraDesc camera = window.document()->description().camera;
    camera.eye = camera.eye + by;
    return window.setCamera(camera);
}

void click(PathsDock* dock, const char* name) {
    auto* button = dock->findChild<QPushButton*>(QString::fromLatin1(name));
    QVERIFY(button);
    button->click();
}

}  // namespace

class StudioPathsDockTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void aPathMadeFromCameraMovesIsSavedAsWalkReadsIt() {
        QTemporaryDir dir;
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        StudioDocument* doc = window.document();
        PathsDock* dock = window.pathsDock();
        QVERIFY(doc->description().paths.empty());
        const Vec3 eye0 = doc->description().camera.eye;

        QVERIFY(dock->newPath());
        QVERIFY(moveCamera(window, Vec3(1.0, 0.0, 0.0)));
        QVERIFY(dock->addKeyframe());
        QVERIFY(moveCamera(window, Vec3(0.0, 0.5, 0.0)));
        QVERIFY(dock->addKeyframe());
        const std::vector<PathDesc>& paths = doc->description().paths;
        QCOMPARE(paths.size(), size_t(1));
        QCOMPARE(paths[0].name, std::string("path"));
        QCOMPARE(paths[0].keyframes.size(), size_t(3));
        // The step after one keyframe is 10 frames; after that, the last step again.
        QCOMPARE(paths[0].keyframes[1].frame, 10.0);
        QCOMPARE(paths[0].keyframes[2].frame, 20.0);
        QCOMPARE(paths[0].keyframes[0].eye, eye0);
        QCOMPARE(paths[0].keyframes[2].eye, eye0 + Vec3(1.0, 0.5, 0.0));
        QCOMPARE(dock->keyframes()->count(), 3);
        QCOMPARE(dock->keyframes()->currentRow(), 2);
        QCOMPARE(dock->frame()->value(), 20.0);

        const QString path = dir.filePath("walk.json");
        QVERIFY(window.saveFile(path));
        const SceneDescription saved = loadScene(path.toStdString());
        QCOMPARE(saved.paths, doc->description().paths);

        // Five steps: the path, two camera moves, two keyframes. Undone, the panel follows.
        QCOMPARE(doc->undoStack()->count(), 5);
        doc->undoStack()->undo();
        QCOMPARE(dock->keyframes()->count(), 2);
        while (doc->undoStack()->canUndo()) doc->undoStack()->undo();
        QCOMPARE(dock->paths()->count(), 0);
        QVERIFY(!dock->frame()->isEnabled());
    }

    void aFrameOutOfOrderAndTheLastKeyframesDeleteAreRefused() {
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        StudioDocument* doc = window.document();
        PathsDock* dock = window.pathsDock();
        QVERIFY(dock->newPath());
        // One keyframe: Delete keeps it and says why.
        click(dock, "deleteKeyframe");
        QCOMPARE(doc->description().paths.at(0).keyframes.size(), size_t(1));
        QVERIFY(window.logDock()->toPlainText().contains("a path keeps at least one keyframe"));

        QVERIFY(dock->addKeyframe());  // at frame 10
        dock->keyframes()->setCurrentRow(0);
        const int steps = doc->undoStack()->count();
        dock->frame()->setValue(15.0);  // after the next keyframe's 10
        QCOMPARE(doc->description().paths[0].keyframes[0].frame, 0.0);
        QCOMPARE(doc->undoStack()->count(), steps);
        QCOMPARE(dock->frame()->value(), 0.0);
        QVERIFY(window.logDock()->toPlainText().contains("Keyframe frame of path: "));
        dock->frame()->setValue(-5.0);  // still before it: taken
        QCOMPARE(doc->description().paths[0].keyframes[0].frame, -5.0);

        // With two keyframes, Delete removes the selected one.
        click(dock, "deleteKeyframe");
        QCOMPARE(doc->description().paths[0].keyframes.size(), size_t(1));
        QCOMPARE(doc->description().paths[0].keyframes[0].frame, 10.0);
    }

    void theSelectedKeyframeDoesNotCarryOverToAnotherPath() {
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        StudioDocument* doc = window.document();
        PathsDock* dock = window.pathsDock();
        click(dock, "newPath");  // the buttons, as the user presses them
        click(dock, "addKeyframe");
        click(dock, "addKeyframe");
        click(dock, "newPath");
        click(dock, "addKeyframe");
        click(dock, "addKeyframe");
        QCOMPARE(doc->description().paths.size(), size_t(2));
        QCOMPARE(doc->description().paths[1].keyframes.size(), size_t(3));
        dock->paths()->setCurrentRow(0);
        dock->keyframes()->setCurrentRow(2);
        dock->paths()->setCurrentRow(1);  // another path: its first keyframe, not its third
        QCOMPARE(dock->keyframes()->currentRow(), 0);
        QCOMPARE(dock->frame()->value(), 0.0);
        // An edit of the same path keeps the selection.
        dock->keyframes()->setCurrentRow(1);
        click(dock, "updateKeyframe");
        QCOMPARE(dock->keyframes()->currentRow(), 1);
        QVERIFY(doc->undoStack()->undoText().contains("path_2"));
        // Del on the list is Delete; deleting the only path empties both lists.
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        dock->keyframes()->setFocus();
        QTest::keyClick(dock->keyframes(), Qt::Key_Delete);
        QCOMPARE(doc->description().paths[1].keyframes.size(), size_t(2));
        click(dock, "deletePath");
        click(dock, "deletePath");
        QVERIFY(doc->description().paths.empty());
        QCOMPARE(dock->paths()->count(), 0);
        QCOMPARE(dock->keyframes()->count(), 0);
    }

    void newKeyframesKeepTheirStepAndTheFormatsRange() {
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        StudioDocument* doc = window.document();
        PathsDock* dock = window.pathsDock();
        QVERIFY(dock->newPath());
        QVERIFY(dock->addKeyframe());
        // Steps of 0.1 stay 0.1 apart in the file (no 0.30000000000000004).
        dock->frame()->setValue(0.1);
        for (int k = 0; k < 5; ++k) QVERIFY(dock->addKeyframe());
        // Each edit makes a new description: look the last keyframe up afresh.
        const auto last = [&] { return doc->description().paths[0].keyframes.back().frame; };
        QCOMPARE(last(), 0.6);
        QVERIFY(doc->json().dump().find("0.30000000000000004") == std::string::npos);
        // Near the format's last frame, a keyframe goes there; at it, no further.
        dock->frame()->setValue(999999995.0);
        QCOMPARE(last(), 999999995.0);
        QVERIFY(dock->addKeyframe());
        QCOMPARE(last(), 1e9);
        QVERIFY(!dock->addKeyframe());
        QVERIFY(window.logDock()->toPlainText().contains("the path ends at the last frame"));
    }

    void renameUpdateAndGoTo() {
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        StudioDocument* doc = window.document();
        PathsDock* dock = window.pathsDock();
        QVERIFY(dock->newPath());
        QVERIFY(dock->newPath());
        QCOMPARE(doc->description().paths.at(1).name, std::string("path_2"));
        // F2's editor commits the typed name as the item's text.
        dock->paths()->item(1)->setText("approach");
        QTRY_COMPARE(doc->description().paths[1].name, std::string("approach"));
        QCOMPARE(dock->paths()->currentRow(), 1);
        // A name another path has is refused, and the list shows the scene's name.
        dock->paths()->item(1)->setText("path");
        QTRY_COMPARE(dock->paths()->item(1)->text(), QStringLiteral("approach"));
        QCOMPARE(doc->description().paths[1].name, std::string("approach"));

        const KeyframeDesc first = doc->description().paths[1].keyframes[0];
        QVERIFY(moveCamera(window, Vec3(0.0, 0.0, 2.0)));
        click(dock, "updateKeyframe");
        const KeyframeDesc updated = doc->description().paths[1].keyframes[0];
        QCOMPARE(updated.eye, first.eye + Vec3(0.0, 0.0, 2.0));
        QCOMPARE(updated.frame, first.frame);

        // Go to: without a viewport the camera is set at once (with one, it flies there).
        QVERIFY(moveCamera(window, Vec3(3.0, 0.0, 0.0)));
        click(dock, "goToKeyframe");
        QCOMPARE(doc->description().camera.eye, updated.eye);
        QCOMPARE(doc->description().camera.target, updated.target);
    }
};

QTEST_MAIN(StudioPathsDockTest)
#include "studio_paths_dock_test.moc"
