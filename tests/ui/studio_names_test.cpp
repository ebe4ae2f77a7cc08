// SPDX-License-Identifier: MIT
//
// Materials, textures and saved views as the user names and edits them: a material or
// texture renamed in its list takes the objects or materials that use it along, a name
// that is taken is refused and the list shows the old one again, a texture in use cannot
// be deleted, a checkerboard's colours and scale are edits, and saved views can be added,
// updated, renamed (the notes follow), deleted (the notes keep their text) and looked
// through. Every one is a single undo step. A light's name is trimmed like the others.
#include <QApplication>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTest>
#include <QUndoStack>

#include "studio/document.h"
#include "studio/lights_dock.h"
#include "studio/main_window.h"
#include "studio/materials_dock.h"
#include "studio/textures_dock.h"
#include "studio/views_dock.h"
#include "studio/widgets.h"

using namespace irt;
using namespace irt::studio;

namespace {
const QString kScenes = QStringLiteral(IRT_SOURCE_DIR "/scenes/");

void openScene(StudioDocument& doc, const QString& name) {
    QString error;
    QVERIFY2(doc.open(kScenes + name, &error), qPrintable(error));
}

/// Renames `list`'s entry `from` to `to` as a user does: F2, type, Enter.
void renameInList(QListWidget* list, const QString& from, const QString& to) {
    auto found = list->findItems(from, Qt::MatchExactly);
    QVERIFY(!found.isEmpty());
    list->setCurrentItem(found.first());
    list->setFocus();
    QTest::keyClick(list, Qt::Key_F2);
    auto* editor = qobject_cast<QLineEdit*>(QApplication::focusWidget());
    QVERIFY2(editor, "F2 opened no editor");
    editor->selectAll();
    QTest::keyClicks(editor, to);
    QTest::keyClick(editor, Qt::Key_Return);
}

int countMaterial(const std::vector<ObjectDesc>& objects, const std::string& material) {
    int n = 0;
    for (const ObjectDesc& o : objects)
        n += (o.material == material) + countMaterial(o.children, material);
    return n;
}
}  // namespace

class StudioNamesTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void aMaterialRenamedInItsListTakesItsObjectsAlong() {
        StudioDocument doc;
        openScene(doc, "museum.json");
        const int users = countMaterial(doc.description().objects, "bronze");
        QVERIFY(users > 0);
        MaterialsDock dock(&doc);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        QApplication::setActiveWindow(&dock);
        renameInList(dock.list(), "bronze", "patina");
        QTRY_VERIFY(doc.description().materials.count("patina"));
        QVERIFY(!doc.description().materials.count("bronze"));
        QCOMPARE(countMaterial(doc.description().objects, "patina"), users);
        QCOMPARE(dock.currentMaterial(), QString("patina"));
        QCOMPARE(doc.undoStack()->count(), 1);

        // A taken name is refused, and the list shows the scene's name again.
        QSignalSpy errors(&doc, &StudioDocument::errorOccurred);
        renameInList(dock.list(), "patina", "glass");
        QTRY_COMPARE(errors.count(), 1);
        QVERIFY(errors.first().first().toString().contains("already a material 'glass'"));
        QTRY_VERIFY(!dock.list()->findItems("patina", Qt::MatchExactly).isEmpty());
        QCOMPARE(doc.undoStack()->count(), 1);

        // The selection follows the rename's undo and redo.
        doc.undoStack()->undo();
        QCOMPARE(countMaterial(doc.description().objects, "bronze"), users);
        QVERIFY(!dock.list()->findItems("bronze", Qt::MatchExactly).isEmpty());
        QCOMPARE(dock.currentMaterial(), QString("bronze"));
        doc.undoStack()->redo();
        QCOMPARE(dock.currentMaterial(), QString("patina"));
    }

    void texturesAreRenamedEditedAndDeletedOnlyWhenUnused() {
        StudioDocument doc;
        openScene(doc, "museum.json");
        TexturesDock dock(&doc);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        QApplication::setActiveWindow(&dock);

        renameInList(dock.list(), "wood", "oak");
        QTRY_VERIFY(doc.description().textures.count("oak"));
        QCOMPARE(QString::fromStdString(doc.description().materials.at("wainscot").texture),
                 QString("oak"));
        QCOMPARE(QString::fromStdString(doc.description().materials.at("bench_wood").texture),
                 QString("oak"));

        // An image texture shows its file; a checkerboard its colours and scale.
        QCOMPARE(dock.file()->text(), QString("textures/wood.png"));
        dock.selectTexture("floor_tiles");
        QCOMPARE(dock.checkerScale()->value(), 8.0);
        dock.checkerScale()->field()->setValue(4.0);
        QCOMPARE(doc.description().textures.at("floor_tiles").checkerScale, 4.0);
        dock.checkerColor(1)->setValue(Color(0.1, 0.2, 0.3));  // from code: no edit
        QCOMPARE(doc.description().textures.at("floor_tiles").checkerColors[1].x, 0.42);

        // floor uses the checkerboard: Delete is refused and says who uses it.
        QSignalSpy errors(&doc, &StudioDocument::errorOccurred);
        const int steps = doc.undoStack()->count();
        dock.findChild<QPushButton*>("deleteTexture")->click();
        QCOMPARE(errors.count(), 1);
        QVERIFY(errors.first().first().toString().contains("used by material 'floor'"));
        QVERIFY(doc.description().textures.count("floor_tiles"));
        QCOMPARE(doc.undoStack()->count(), steps);

        // A new checkerboard is unused: it can go.
        dock.findChild<QPushButton*>("addChecker")->click();
        QCOMPARE(dock.currentTexture(), QString("checker"));
        QVERIFY(doc.description().textures.count("checker"));
        dock.list()->setFocus();
        QTest::keyClick(dock.list(), Qt::Key_Delete);  // the Delete button's key
        QVERIFY(!doc.description().textures.count("checker"));

        // After a delete the selection stays on its row: the texture that followed.
        dock.findChild<QPushButton*>("addChecker")->click();
        dock.findChild<QPushButton*>("addChecker")->click();
        QCOMPARE(dock.currentTexture(), QString("checker_2"));
        QCOMPARE(dock.list()->currentRow(), 1);  // checker, checker_2, circles, ...
        dock.findChild<QPushButton*>("deleteTexture")->click();
        QVERIFY(!doc.description().textures.count("checker_2"));
        QCOMPARE(dock.currentTexture(), QString("circles"));

        // Each was one step: undo them all and the scene is as opened.
        while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
        QVERIFY(!doc.isModified());
        QVERIFY(doc.description().textures.count("wood"));
        QCOMPARE(doc.description().textures.at("floor_tiles").checkerScale, 8.0);
    }

    void aLightsNameIsTrimmedAsEveryOtherName() {
        StudioDocument doc;
        openScene(doc, "sphere.json");
        LightsDock dock(&doc);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        auto* name = dock.findChild<QLineEdit*>();
        QVERIFY(name);
        QCOMPARE(name->text(), QString("key"));
        name->selectAll();
        QTest::keyClicks(name, " key2 ");
        QTest::keyClick(name, Qt::Key_Return);
        QCOMPARE(doc.description().lights[0].name, std::string("key2"));
        QCOMPARE(name->text(), QString("key2"));
    }

    void savedViewsAreAddedUpdatedRenamedDeletedAndLookedThrough() {
        MainWindow window;  // no viewport: looking through a view sets the camera at once
        StudioDocument& doc = *window.document();
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        ViewsDock& dock = *window.viewsDock();
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QApplication::setActiveWindow(&window);
        QCOMPARE(dock.list()->count(), 2);  // front, highlight
        QCOMPARE(QString::fromStdString(doc.description().annotations[0].view),
                 QString("highlight"));

        // Look through a view: the camera becomes the view's, as an undoable edit.
        dock.selectView("highlight");
        const CameraDesc highlight = doc.description().views[1].camera;
        QVERIFY(!(doc.description().camera == highlight));
        dock.findChild<QPushButton*>("goToView")->click();
        QVERIFY(doc.description().camera == highlight);

        // Save the current camera, move it, and Update the saved view to the new one.
        QVERIFY(dock.saveCurrentCamera());
        QCOMPARE(dock.currentView(), QString("view"));
        CameraDesc moved = highlight;
        moved.eye.x += 1.0;
        QVERIFY(window.setCamera(moved));
        dock.findChild<QPushButton*>("updateView")->click();
        QVERIFY(doc.description().views[2].camera == moved);

        // Rename with F2: the note that shows the view follows.
        renameInList(dock.list(), "highlight", "glint");
        QTRY_COMPARE(QString::fromStdString(doc.description().annotations[0].view),
                     QString("glint"));
        QCOMPARE(QString::fromStdString(doc.description().views[1].name), QString("glint"));

        // Delete: the note keeps its text and loses the view.
        const std::string text = doc.description().annotations[0].text;
        dock.findChild<QPushButton*>("deleteView")->click();
        QCOMPARE(doc.description().views.size(), size_t(2));
        QCOMPARE(doc.description().annotations[0].text, text);
        QVERIFY(doc.description().annotations[0].view.empty());

        while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
        QVERIFY(!doc.isModified());
        QCOMPARE(QString::fromStdString(doc.description().annotations[0].view),
                 QString("highlight"));
        QCOMPARE(dock.list()->count(), 2);
    }
};

QTEST_MAIN(StudioNamesTest)
#include "studio_names_test.moc"
