// SPDX-License-Identifier: MIT
//
// The Camera and settings panel: each field is one undoable edit of the scene, written where
// the scene format keeps it; a value the scene refuses (a target on the eye) does not stay
// in its field; a camera moved elsewhere (the viewport, an undo) shows at once; what is
// edited is saved with the scene.
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include "scene/load.h"
#include "studio/document.h"
#include "studio/log_dock.h"
#include "studio/main_window.h"
#include "studio/settings_dock.h"
#include "studio/widgets.h"

using namespace irt;
using namespace irt::studio;

namespace {

const QString kSphere = QStringLiteral(IRT_SOURCE_DIR "/scenes/sphere.json");

/// Types `value` into the `component`th field of `edit`, as the user does.
void typeInto(Vec3Edit* edit, int component, double value) {
    edit->findChildren<QDoubleSpinBox*>().at(component)->setValue(value);
}

}  // namespace

class StudioSettingsDockTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void eachFieldIsOneUndoableEdit() {
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        StudioDocument* doc = window.document();
        SettingsDock* dock = window.settingsDock();
        QVERIFY(dock);
        const SceneDescription before = *doc->snapshot();
        QCOMPARE(dock->fov()->value(), before.camera.fovYDeg);
        QCOMPARE(dock->width()->value(), before.settings.width);

        typeInto(dock->eye(), 1, 2.5);
        dock->fov()->setValue(55.0);
        dock->width()->setValue(800);
        dock->height()->setValue(500);
        dock->epsilon()->setValue(0.05);
        dock->maxDepth()->setValue(7);
        typeInto(dock->background()->findChild<Vec3Edit*>(), 0, 0.2);  // the red
        dock->ambient()->setValue(Color(0.5));                         // from code: no edit
        const SceneDescription& after = doc->description();
        QCOMPARE(after.camera.eye, Vec3(before.camera.eye.x, 2.5, before.camera.eye.z));
        QCOMPARE(after.camera.target, before.camera.target);
        QCOMPARE(after.camera.fovYDeg, 55.0);
        QCOMPARE(after.settings.width, 800);
        QCOMPARE(after.settings.height, 500);
        QCOMPARE(after.settings.epsilon, 0.05);
        QCOMPARE(after.settings.maxDepth, 7);
        QCOMPARE(after.settings.background.x, 0.2);
        QCOMPARE(after.settings.ambient, before.settings.ambient);
        QCOMPARE(doc->undoStack()->count(), 7);
        QVERIFY(doc->json()["settings"]["max_depth"] == Json(7));
        QVERIFY(doc->json()["camera"]["fov_y_deg"] == Json(55.0));

        // Undone one by one, the fields follow the scene back.
        doc->undoStack()->undo();
        QCOMPARE(doc->description().settings.background, before.settings.background);
        doc->undoStack()->undo();
        QCOMPARE(dock->maxDepth()->value(), before.settings.maxDepth);
        while (doc->undoStack()->canUndo()) doc->undoStack()->undo();
        QCOMPARE(*doc->snapshot(), before);
        QCOMPARE(dock->eye()->value(), before.camera.eye);
        QCOMPARE(dock->fov()->value(), before.camera.fovYDeg);
        QCOMPARE(dock->width()->value(), before.settings.width);
        QCOMPARE(dock->epsilon()->value(), before.settings.epsilon);
        QVERIFY(!doc->isModified());
    }

    void aCameraTheSceneRefusesDoesNotStayInItsFields() {
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        StudioDocument* doc = window.document();
        SettingsDock* dock = window.settingsDock();
        const CameraDesc before = doc->description().camera;
        // The up vector along the view direction leaves the camera no frame.
        const Vec3 along = before.target - before.eye;
        dock->up()->setValue(Vec3(along.x, along.y, 0.0));
        typeInto(dock->up(), 2, along.z);
        QCOMPARE(doc->description().camera, before);
        QCOMPARE(doc->undoStack()->count(), 0);
        QCOMPARE(dock->up()->value(), before.up);
        // Said in the log, as any refused edit is.
        QVERIFY(window.logDock()->toPlainText().contains("Camera up: "));
    }

    void noPanelTitleHasAnAmpersand() {
        // A dock's title is its tab's and its View menu entry's text, where & marks a key.
        MainWindow window;
        for (const QDockWidget* dock : window.findChildren<QDockWidget*>())
            QVERIFY2(!dock->windowTitle().contains('&'), qPrintable(dock->windowTitle()));
    }

    void aCameraMovedElsewhereShowsAtOnce() {
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        SettingsDock* dock = window.settingsDock();
        CameraDesc moved = window.document()->description().camera;
        moved.eye = moved.eye + Vec3(1.0, 0.0, 0.0);
        moved.fovYDeg = 30.0;
        QVERIFY(window.setCamera(moved, 1));  // as the viewport's navigation does
        QCOMPARE(dock->eye()->value(), moved.eye);
        QCOMPARE(dock->fov()->value(), 30.0);
        window.document()->undoStack()->undo();
        QCOMPARE(dock->fov()->value(), 40.0);
    }

    void whatIsEditedIsSaved() {
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        MainWindow window;
        QVERIFY(window.openFile(kSphere, false));
        SettingsDock* dock = window.settingsDock();
        dock->maxDepth()->setValue(3);
        dock->fov()->setValue(25.0);
        QVERIFY(window.saveFile(path));
        const SceneDescription saved = loadScene(path.toStdString());
        QCOMPARE(saved.settings.maxDepth, 3);
        QCOMPARE(saved.camera.fovYDeg, 25.0);
        // And a scene opened shows its own values.
        QVERIFY(window.openFile(kSphere, false));
        QCOMPARE(dock->maxDepth()->value(), 2);
        QCOMPARE(dock->fov()->value(), 40.0);
    }
};

QTEST_MAIN(StudioSettingsDockTest)
#include "studio_settings_dock_test.moc"
