// SPDX-License-Identifier: MIT
//
// The studio's edits: tree-model operations and their undo, and material and light edits
// that reach the SceneDescription and the rendered image; one slider drag is one step; an
// object added to a new scene brings a default material; a texture outside the scene's
// folder is refused with a dialog; a long camera drag stays one undo step of a few
// operations.
#include <QApplication>
#include <QComboBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QTreeView>
#include <QUndoStack>

#include "edit/scene_edits.h"
#include "image/image.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "studio/document.h"
#include "studio/lights_dock.h"
#include "studio/main_window.h"
#include "studio/materials_dock.h"
#include "studio/patch_command.h"
#include "studio/scene_dock.h"
#include "studio/scene_tree_model.h"
#include "studio/widgets.h"

using namespace irt;
using namespace irt::studio;
using Json = nlohmann::json;

namespace {
const QString kScenes = QStringLiteral(IRT_SOURCE_DIR "/scenes/");

double meanRadiance(const SceneDescription& desc) {
    Scene scene(desc);
    FrameResult f = renderBase(scene, Camera(desc.camera, 32, 24), RenderOptions{});
    double sum = 0.0;
    for (const auto& p : f.image.pixels()) sum += p.x + p.y + p.z;
    return sum / double(f.image.pixels().size());
}

/// A window with shadows.json open, and its Scene panel's tree.
struct ShadowsTree {
    MainWindow window;
    bool opened = window.openFile(kScenes + "shadows.json", false);
    StudioDocument* doc = window.document();
    SceneDock* dock = window.sceneDock();
    QTreeView* view = dock->view();
    /// The tree's row of the object at `p`.
    QModelIndex row(const ObjectPath& p) const {
        return dock->proxy()->mapFromSource(dock->model()->indexOf(p));
    }
};
}  // namespace

class StudioEditTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void treeOperationsUndo() {
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "museum.json", &error), qPrintable(error));
        SceneTreeModel model(&doc);
        const std::string original = doc.scene().text();
        const int top = model.rowCount();
        QCOMPARE(top, int(doc.description().objects.size()));

        QModelIndex added = model.addObject("sphere", {});
        QVERIFY(added.isValid());
        QCOMPARE(model.rowCount(), top + 1);
        QCOMPARE(model.data(added).toString(), QString("sphere"));

        QVERIFY(model.renameObject(added, "ball"));
        QCOMPARE(QString::fromStdString(doc.description().objects.back().name), QString("ball"));
        QVERIFY(!model.renameObject(model.index(top, 0), "floor"));  // taken: refused

        QVERIFY(model.duplicateObject(model.index(top, 0)));
        QCOMPARE(model.rowCount(), top + 2);
        QCOMPARE(model.data(model.index(top + 1, 0)).toString(), QString("ball_copy"));

        // Reparent the copy into the first group, as a drop does.
        QModelIndex group = model.index(0, 0);
        int inGroup = model.rowCount(group);
        QVERIFY(model.moveObject(model.index(top + 1, 0), group, 0));
        QCOMPARE(model.rowCount(), top + 1);
        QCOMPARE(model.rowCount(model.index(0, 0)), inGroup + 1);
        QCOMPARE(model.data(model.index(0, 0, model.index(0, 0))).toString(), QString("ball_copy"));

        QVERIFY(model.removeObject(model.index(top, 0)));
        QCOMPARE(model.rowCount(), top);

        QCOMPARE(doc.undoStack()->count(), 5);
        while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
        QCOMPARE(doc.scene().text(), original);
        QCOMPARE(model.rowCount(), top);
        QVERIFY(!doc.isModified());
        for (int i = 0; i < 5; ++i) doc.undoStack()->redo();
        QCOMPARE(model.rowCount(), top);
        QCOMPARE(model.rowCount(model.index(0, 0)), inGroup + 1);
        QVERIFY(doc.isModified());
    }

    void aBlankNameIsRefusedNotTakenAsUnnaming() {
        // Every other rename refuses an empty name; an object's did not, and silently
        // dropped it (the tree then showed "(group 7)").
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        SceneTreeModel model(&doc);
        QSignalSpy errors(&doc, &StudioDocument::errorOccurred);
        QVERIFY(!model.renameObject(model.index(0, 0), "   "));
        QCOMPARE(doc.description().objects[0].name, std::string("ball"));
        QCOMPARE(doc.undoStack()->count(), 0);
        QCOMPARE(errors.count(), 1);
        QVERIFY(errors.at(0).at(0).toString().contains("blank"));
    }

    void theTreeKeepsItsSelectionAndOpenGroupsOnTheSameObjects() {
        // Unnamed objects go by their place; after a move, an add or a delete above them
        // that place is another object's. The UX review moved the sphere at
        // objects[3].children[1] into the grating, and the selection landed on a cylinder.
        ShadowsTree t;
        QVERIFY(t.opened);
        MainWindow& window = t.window;
        StudioDocument* doc = t.doc;
        SceneDock* dock = t.dock;
        QTreeView* view = t.view;
        auto proxyOf = [&](const ObjectPath& p) { return t.row(p); };
        view->expand(proxyOf({3}));  // stalks
        view->expand(proxyOf({6}));  // table
        QVERIFY(window.selectObject("objects[3].children[1]"));
        const std::string sphereCenter = doc->json()["objects"][3]["children"][1].dump();
        auto selectedJson = [&] {
            return doc->json().at(Json::json_pointer(objectPointer(dock->selectedPath()))).dump();
        };
        QCOMPARE(selectedJson(), sphereCenter);

        // Move it into the grating (objects[4]), as a drop does.
        QVERIFY(dock->model()->moveObject(dock->model()->indexOf({3, 1}),
                                          dock->model()->indexOf({4}), 0));
        QCOMPARE(dock->selectedPath(), (ObjectPath{4, 0}));
        QCOMPARE(selectedJson(), sphereCenter);
        QVERIFY(view->isExpanded(proxyOf({3})));
        QVERIFY(view->isExpanded(proxyOf({6})));
        // Undo and redo take it along too.
        doc->undoStack()->undo();
        QCOMPARE(dock->selectedPath(), (ObjectPath{3, 1}));
        QVERIFY(view->isExpanded(proxyOf({3})));
        doc->undoStack()->redo();
        QCOMPARE(dock->selectedPath(), (ObjectPath{4, 0}));

        // An object added above the open table: the table stays open under its new place.
        QVERIFY(doc->applyEdit(moveObjectPatch(doc->json(), {9}, {}, 0),
                               "pebble first"));             // by a patch alone
        QVERIFY(view->isExpanded(proxyOf({7})));             // the table, one row down
        QCOMPARE(dock->selectedPath(), (ObjectPath{5, 0}));  // the sphere, in the grating

        // Duplicate selects the copy; undoing a delete selects the object again.
        window.selectObject("pillar");
        QVERIFY(dock->model()->duplicateObject(dock->model()->indexOf({9})));
        QCOMPARE(QString::fromStdString(findObject(doc->description(), dock->selectedPath())->name),
                 QString("pillar_copy"));
        window.selectObject("pillar");
        QVERIFY(dock->model()->removeObject(dock->model()->indexOf({9})));
        QVERIFY(dock->selectedPath().empty());
        doc->undoStack()->undo();
        QCOMPARE(QString::fromStdString(findObject(doc->description(), dock->selectedPath())->name),
                 QString("pillar"));
    }

    void theFilterKeepsTheOpenGroupsItHides() {
        // A filter hid the open stalks group; a rebuild meanwhile (any edit) walked only
        // the rows shown, and the group came back closed when the filter was cleared.
        ShadowsTree t;
        QVERIFY(t.opened);
        StudioDocument* doc = t.doc;
        SceneDock* dock = t.dock;
        QTreeView* view = t.view;
        auto proxyOf = [&](const ObjectPath& p) { return t.row(p); };
        view->expand(proxyOf({3}));  // stalks
        QVERIFY(!view->isExpanded(proxyOf({6})));
        dock->filter()->setText("table_leg");
        QVERIFY(!proxyOf({3}).isValid());         // hidden
        QVERIFY(view->isExpanded(proxyOf({6})));  // opened to show the match
        QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/objects/9/radius", 0.3), "radius"));
        dock->filter()->clear();
        QVERIFY(view->isExpanded(proxyOf({3})));
        QVERIFY(!view->isExpanded(proxyOf({6})));  // the filter's opening goes with it
        QVERIFY(!view->isExpanded(proxyOf({4})));
        // An edit that moves the open group (the pebble to the top) takes it along, hidden.
        dock->filter()->setText("pebble");
        QVERIFY(doc->applyEdit(moveObjectPatch(doc->json(), {9}, {}, 0), "pebble first"));
        dock->filter()->clear();
        QVERIFY(view->isExpanded(proxyOf({4})));  // the stalks, one row down
        QVERIFY(!view->isExpanded(proxyOf({3})));
    }

    void aReorderThatKeepsTheTreesShapeMovesTheSelectionToo() {
        // Leaves swapping places among leaves keep every path: the tree is not rebuilt,
        // and the selected row was left on the object that took the place (the review).
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "shadows.json", false));
        StudioDocument* doc = window.document();
        SceneDock* dock = window.sceneDock();
        QVERIFY(window.selectObject("objects[3].children[1]"));
        const std::string selected = doc->json()["objects"][3]["children"][1].dump();
        QVERIFY(dock->model()->moveObject(dock->model()->indexOf({3, 1}),
                                          dock->model()->indexOf({3}), -1));
        QCOMPARE(dock->selectedPath(), (ObjectPath{3, 9}));
        QCOMPARE(doc->json()["objects"][3]["children"][9].dump(), selected);
        doc->undoStack()->undo();
        QCOMPARE(dock->selectedPath(), (ObjectPath{3, 1}));
    }

    void anObjectAddedToANewSceneGetsADefaultMaterial() {
        // File > New has no materials, and a top-level primitive must name one.
        StudioDocument doc;
        doc.newScene();
        QVERIFY(doc.description().materials.empty());
        SceneTreeModel model(&doc);
        const QModelIndex added = model.addObject("sphere", {});
        QVERIFY(added.isValid());
        QCOMPARE(doc.description().objects.size(), size_t(1));
        QCOMPARE(doc.description().objects[0].material, std::string("default"));
        QVERIFY(doc.description().materials.count("default") == 1);
        // One step: undo takes the material with the object.
        QCOMPARE(doc.undoStack()->count(), 1);
        doc.undoStack()->undo();
        QVERIFY(doc.description().objects.empty());
        QVERIFY(doc.description().materials.empty());
        // With a material there, the object takes it and nothing is added.
        doc.undoStack()->redo();
        QVERIFY(model.addObject("box", {}).isValid());
        QCOMPARE(doc.description().objects[1].material, std::string("default"));
        QCOMPARE(doc.description().materials.size(), size_t(1));
    }

    void anObjectAddedUnderAGroupWithoutAMaterialGetsOne() {
        // A primitive inherits its nearest ancestor's material; a group needs none of its
        // own, so a sphere added under a bare group must name one, or the edit is refused.
        StudioDocument doc;
        doc.newScene();
        QVERIFY(doc.applyEdit(
            addObjectPatch(doc.json(), {},
                           {{"type", "group"}, {"name", "bare"}, {"children", Json::array()}}),
            "bare group"));
        QVERIFY(doc.description().objects.at(0).material.empty());
        SceneTreeModel model(&doc);
        const QModelIndex bare = model.index(0, 0);
        QVERIFY(model.addObject("sphere", bare).isValid());
        QCOMPARE(doc.description().objects[0].children.size(), size_t(1));
        QCOMPARE(doc.description().objects[0].children[0].material, std::string("default"));

        // Under a group that names one, the new object inherits it and names none.
        QVERIFY(doc.applyEdit(
            Json::array({{{"op", "add"}, {"path", "/objects/0/material"}, {"value", "default"}}}),
            "group material"));
        QVERIFY(model.addObject("box", model.index(0, 0)).isValid());
        QCOMPARE(doc.description().objects[0].children.size(), size_t(2));
        QVERIFY(doc.description().objects[0].children[1].material.empty());
    }

    void dropMimeDataMoves() {
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "csg.json", &error));
        SceneTreeModel model(&doc);
        QVERIFY(model.rowCount() >= 2);
        QString second = model.data(model.index(1, 0)).toString();
        std::unique_ptr<QMimeData> mime(model.mimeData({model.index(1, 0)}));
        QVERIFY(model.dropMimeData(mime.get(), Qt::MoveAction, 0, 0, {}) == false);
        QCOMPARE(model.data(model.index(0, 0)).toString(), second);
        doc.undoStack()->undo();
        QCOMPARE(model.data(model.index(1, 0)).toString(), second);
    }

    void aTextureOutsideTheScenesFolderIsRefusedWithADialog() {
        QTemporaryDir dir;  // not below scenes/
        const QString image = dir.filePath("outside.png");
        writeImage(Image(2, 2), image.toStdString());
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "sphere.json", &error));
        MaterialsDock dock(&doc);
        dock.list()->setCurrentRow(0);
        const std::string before = doc.scene().text();
        QSignalSpy refused(&doc, &StudioDocument::errorOccurred);
        QTimer::singleShot(0, &dock, [image] {
            auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
            QVERIFY(dialog);
            dialog->selectFile(image);
            static_cast<QDialog*>(dialog)->accept();  // QFileDialog's is protected
        });
        auto* file = dock.findChild<QPushButton*>("textureFile");
        QVERIFY(file);
        file->click();
        QCOMPARE(refused.count(), 1);
        QVERIFY(refused.first().first().toString().contains("outside the scene's folder"));
        auto* box = dock.findChild<QMessageBox*>("errorBox");
        QVERIFY(box);
        QVERIFY(box->text().contains("outside.png"));
        QCOMPARE(doc.scene().text(), before);
        QCOMPARE(doc.undoStack()->count(), 0);
    }

    void aLongCameraDragStaysOneSmallStep() {
        // 2000 steps of one gesture, moving the eye, then the target as well (a pan), then
        // only the field of view: one undo step, one operation per number it changed, and
        // its undo and redo land on the first and last cameras.
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "sphere.json", &error));
        const CameraDesc first = doc.description().camera;
        CameraDesc camera = first;
        const QString key = QStringLiteral("camera#7");
        QElapsedTimer clock;
        clock.start();
        for (int k = 1; k <= 2000; ++k) {
            camera.eye.x = first.eye.x + 1e-3 * k;
            if (k > 1000)
                camera.target.y = first.target.y + 1e-3 * (k - 1000);
            if (k > 1900)
                camera.fovYDeg = first.fovYDeg + 0.01 * (k - 1900);
            QVERIFY(doc.applyEdit(setValuePatch(doc.json(), "/camera", cameraJson(camera)),
                                  "Camera", key));
        }
        qInfo("2000 merged camera steps: %lld ms", (long long)clock.elapsed());
        QCOMPARE(doc.undoStack()->count(), 1);
        auto* step = dynamic_cast<const PatchCommand*>(doc.undoStack()->command(0));
        QVERIFY(step);
        QVERIFY2(step->edit().forward.size() <= 3 && step->edit().inverse.size() <= 3,
                 qPrintable(QString::number(step->edit().forward.size())));
        QVERIFY(step->edit().cameraOnly);
        const CameraDesc last = doc.description().camera;
        clock.restart();
        doc.undoStack()->undo();
        qInfo("their undo: %lld ms", (long long)clock.elapsed());
        QCOMPARE(doc.description().camera, first);
        doc.undoStack()->redo();
        QCOMPARE(doc.description().camera, last);
    }

    void materialEditReachesSceneAndRenderer() {
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "sphere.json", &error));
        MaterialsDock dock(&doc);
        QVERIFY(dock.list()->count() > 0);
        dock.list()->setCurrentRow(0);
        std::string name = dock.currentMaterial().toStdString();
        double before = meanRadiance(doc.description());

        // A drag: many values, one undo step.
        SliderSpin* rough = dock.roughness();
        rough->slider()->setSliderDown(true);
        Q_EMIT rough->slider()->sliderPressed();
        for (int v : {100, 300, 500, 700}) rough->slider()->setValue(v);
        rough->slider()->setSliderDown(false);
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.description().materials.at(name).roughness, rough->value());
        // The field takes what the format allows beyond the slider's range.
        rough->field()->setValue(2.5);
        QCOMPARE(doc.description().materials.at(name).roughness, 2.5);
        QCOMPARE(rough->slider()->value(), rough->slider()->maximum());
        QCOMPARE(doc.undoStack()->count(), 2);
        doc.undoStack()->undo();

        // Diffuse to black through the colour fields: the image gets darker.
        dock.diffuse()->setValue(Color(0.0));
        Q_EMIT dock.diffuse()->edited(Color(0.0), nextGesture());
        QCOMPARE(doc.description().materials.at(name).diffuse, Color(0.0));
        QCOMPARE(Scene(doc.description()).materials()[0].diffuse, Color(0.0));
        QVERIFY(meanRadiance(doc.description()) < before);
        QCOMPARE(doc.undoStack()->count(), 2);
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QCOMPARE(meanRadiance(doc.description()), before);
    }

    void holdingTheSlidersGrooveIsOneUndoStep() {
        // Held down on the groove, the slider page-steps again and again; each step was an
        // undo step of its own (the studio review). One press is one step, a second its own.
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "sphere.json", &error));
        MaterialsDock dock(&doc);
        dock.list()->setCurrentRow(0);
        dock.resize(400, 600);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        QSlider* slider = dock.roughness()->slider();
        slider->setValue(0);
        const int start = doc.undoStack()->count();
        const QPoint end(slider->width() - 2, slider->height() / 2);  // far from the handle
        QTest::mousePress(slider, Qt::LeftButton, {}, end);
        QTest::qWait(1200);  // Qt's first repeat comes after 500 ms, then every 50 ms
        QTest::mouseRelease(slider, Qt::LeftButton, {}, end);
        QVERIFY2(slider->value() >= 3 * slider->pageStep(),
                 qPrintable(QString("value %1").arg(slider->value())));
        QCOMPARE(doc.undoStack()->count(), start + 1);
        QTest::mouseClick(slider, Qt::LeftButton, {}, end);
        QCOMPARE(doc.undoStack()->count(), start + 2);
        // A press whose release the slider never gets (the panel hid under it, or a modal
        // dialog took the focus) ends there: a key step after it is a step of its own, not
        // a part of that press.
        QTest::mousePress(slider, Qt::LeftButton, {}, end);
        QCOMPARE(doc.undoStack()->count(), start + 3);
        slider->hide();
        slider->show();
        QTest::keyClick(slider, Qt::Key_Left);
        QCOMPARE(doc.undoStack()->count(), start + 4);
    }

    void switchingALightsTypeKeepsItsPlaceInThePicture() {
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "sphere.json", &error));  // "key": a point light
        QVERIFY(doc.applyEdit(setValuePatch(doc.json(), "/lights/0/falloff", "inverse_square"),
                              "falloff"));
        LightsDock dock(&doc);
        dock.list()->setCurrentRow(0);
        auto* type = dock.findChild<QComboBox*>();
        QVERIFY(type);
        auto choose = [&](const char* kind) {
            type->setCurrentIndex(type->findData(QString(kind)));
            Q_EMIT type->activated(type->currentIndex());
        };
        const int steps = doc.undoStack()->count();
        choose("point");  // the same type: nothing changes, the falloff stays
        QCOMPARE(doc.undoStack()->count(), steps);
        QCOMPARE(doc.description().lights[0].falloff, LightDesc::Falloff::InverseSquare);
        const CameraDesc camera = doc.description().camera;
        const Vec3 lamp = doc.description().lights[0].position;
        choose("directional");  // shining from where the lamp was to what the camera sees
        QCOMPARE(doc.description().lights[0].type, LightDesc::Type::Directional);
        QCOMPARE(doc.description().lights[0].direction, camera.target - lamp);
        choose("point");  // up that direction from the target, as far as the camera is
        const Vec3 back = doc.description().lights[0].position;
        QVERIFY(glm::length(back - camera.target) > 0.0);
        QVERIFY(std::abs(glm::length(back - camera.target) -
                         glm::length(camera.eye - camera.target)) < 1e-9);
        QVERIFY(glm::length(glm::normalize(back - camera.target) -
                            glm::normalize(lamp - camera.target)) < 1e-9);
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QCOMPARE(doc.description().lights[0].position, lamp);
        QCOMPARE(doc.description().lights[0].falloff, LightDesc::Falloff::InverseSquare);
    }

    void lightEditReachesSceneAndRenderer() {
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "sphere.json", &error));
        LightsDock dock(&doc);
        QVERIFY(dock.list()->count() > 0);
        dock.list()->setCurrentRow(0);
        double before = meanRadiance(doc.description());
        Q_EMIT dock.color()->edited(Color(0.0), nextGesture());
        QCOMPARE(doc.description().lights[0].color, Color(0.0));
        QCOMPARE(Scene(doc.description()).lights()[0].color, Color(0.0));
        QVERIFY(meanRadiance(doc.description()) < before);
        // A refused edit (negative colour) changes nothing and says why.
        QSignalSpy errors(&doc, &StudioDocument::errorOccurred);
        QVERIFY(!doc.applyEdit(setValuePatch(doc.json(), "/lights/0/color", vec3Json(Vec3(-1.0))),
                               "bad"));
        QCOMPARE(errors.count(), 1);
        QCOMPARE(doc.description().lights[0].color, Color(0.0));
        doc.undoStack()->undo();
        QCOMPARE(meanRadiance(doc.description()), before);
    }
};

QTEST_MAIN(StudioEditTest)
#include "studio_edit_test.moc"
