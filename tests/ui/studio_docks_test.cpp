// SPDX-License-Identifier: MIT
//
// The docks as a user drives them: a rename typed into Properties and left with Tab keeps
// its field alive until the event is over; a value the scene refuses does not stay in its
// field; a pointed cone shows its top radius; a rename (and its undo) keeps the selection
// on the renamed object; an undo that fails (a texture gone from disk) leaves the scene
// counted as modified; text typed into a note survives other edits and goes into the scene
// when the field is left; the scene tree takes Del and Ctrl+D, and the Edit menu has them and
// Rename for the selected object; Ctrl+Z and Ctrl+Shift+Z in a
// number field undo and redo the scene once the field has committed (its own typing before).
#include <QAbstractSpinBox>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QPointer>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>
#include <QWheelEvent>
#include <cmath>

#include "edit/scene_edits.h"
#include "studio/annotations_dock.h"
#include "studio/document.h"
#include "studio/main_window.h"
#include "studio/materials_dock.h"
#include "studio/properties_dock.h"
#include "studio/scene_dock.h"
#include "studio/stats_dock.h"
#include "studio/widgets.h"

using namespace irt;
using namespace irt::studio;

namespace {
const QString kScenes = QStringLiteral(IRT_SOURCE_DIR "/scenes/");

/// The field of the Properties row labelled `label`.
template <typename Field>
Field* propertiesField(PropertiesDock& dock, const QString& label) {
    auto* layout = dock.findChild<QFormLayout*>();
    for (int r = 0; layout && r < layout->rowCount(); ++r) {
        auto* l = layout->itemAt(r, QFormLayout::LabelRole);
        auto* f = layout->itemAt(r, QFormLayout::FieldRole);
        if (l && f && qobject_cast<QLabel*>(l->widget()) &&
            qobject_cast<QLabel*>(l->widget())->text() == label)
            return qobject_cast<Field*>(f->widget());
    }
    return nullptr;
}

/// Shows `window` with sphere.json open and its ball selected.
bool showTheBall(MainWindow& window) {
    window.show();
    if (!QTest::qWaitForWindowExposed(&window) || !window.openFile(kScenes + "sphere.json", false))
        return false;
    return window.selectObject("ball");
}

double ballRadius(MainWindow& window) {
    return std::get<SphereDesc>(window.document()->description().objects[0].shape).radius;
}

/// The Properties panel's radius field of the selected ball.
QDoubleSpinBox* radiusField(MainWindow& window) {
    auto* props = window.findChild<PropertiesDock*>();
    return props ? propertiesField<QDoubleSpinBox>(*props, "radius") : nullptr;
}
}  // namespace

class StudioDocksTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void numberFieldsShowNoTrailingZeros() {
        QWidget parent;
        QDoubleSpinBox* field = makeNumberField(-1e6, 1e6, &parent);
        field->setLocale(QLocale::c());
        const std::pair<double, const char*> shown[] = {
            {0.7, "0.7"}, {1.0, "1"},     {-11.97, "-11.97"},    {0.1234567, "0.123457"},
            {-1e-9, "0"}, {250.0, "250"}, {0.000001, "0.000001"}};
        for (const auto& [value, text] : shown) {
            field->setValue(value);
            QCOMPARE(field->text(), QString(text));
        }
        // Typed values are read as before, to 6 decimals.
        parent.show();
        field->setFocus();
        field->selectAll();
        QTest::keyClicks(field, "2.5");
        QTest::keyClick(field, Qt::Key_Return);
        QCOMPARE(field->value(), 2.5);
        QCOMPARE(field->text(), QString("2.5"));
    }

    void aVec3EditChangesOnlyTheComponentTypedInto() {
        // The fields round to 6 decimals and clamp to ±1e6; the components left alone go
        // back to the scene as they were.
        QWidget parent;
        auto* edit = new Vec3Edit(&parent);
        edit->setValue(Vec3(2.5e6, 1e-7, 0.1234567));
        QSignalSpy edited(edit, &Vec3Edit::edited);
        auto fields = edit->findChildren<QDoubleSpinBox*>();
        QCOMPARE(fields.size(), 3);
        fields[2]->setValue(0.5);
        QCOMPARE(edited.count(), 1);
        QCOMPARE(edited.at(0).at(0).value<Vec3>(), Vec3(2.5e6, 1e-7, 0.5));
        QCOMPARE(edit->value(), Vec3(2.5e6, 1e-7, 0.5));
    }

    void renameLeftWithTabKeepsItsFieldUntilTheEventIsOver() {
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        PropertiesDock dock(&doc);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        dock.showObject("ball");
        for (int round = 0; round < 3; ++round) {
            QPointer<QLineEdit> name = propertiesField<QLineEdit>(dock, "Name");
            QVERIFY(name);
            QApplication::setActiveWindow(&dock);
            name->setFocus(Qt::MouseFocusReason);
            QTRY_VERIFY(name->hasFocus());
            name->selectAll();
            const QString typed = QString("orb%1").arg(round);
            QTest::keyClicks(name, typed);
            // Tab: focus-out ends the edit. Rebuilding the form inside that event deleted
            // the field under Qt's own focus-out code (a use after free).
            QTest::keyClick(name, Qt::Key_Tab);
            QVERIFY2(name, "the name field was deleted inside its own focus-out event");
            QCOMPARE(QString::fromStdString(doc.description().objects[0].name), typed);
            QTRY_VERIFY(!name);  // rebuilt once back in the event loop
            QCOMPARE(propertiesField<QLineEdit>(dock, "Name")->text(), typed);
            dock.showObject(typed);
        }
    }

    void aRefusedValueDoesNotStayInItsField() {
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        PropertiesDock dock(&doc);
        dock.showObject("ball");
        auto* radius = propertiesField<QDoubleSpinBox>(dock, "radius");
        QVERIFY(radius);
        const double before = radius->value();
        QSignalSpy errors(&doc, &StudioDocument::errorOccurred);
        radius->setValue(-2.0);  // the scene format wants a positive radius
        QCOMPARE(errors.count(), 1);
        QVERIFY(!doc.isModified());
        QTRY_COMPARE(propertiesField<QDoubleSpinBox>(dock, "radius")->value(), before);
    }

    void aPointedConeShowsItsTopRadius() {
        // Canonical JSON leaves top_radius out when it is 0; the field is still there.
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        QVERIFY(doc.applyEdit(addObjectPatch(doc.json(), {},
                                             {{"name", "spike"},
                                              {"material", "shiny_red"},
                                              {"type", "cone"},
                                              {"base", {0, 0, 0}},
                                              {"top", {0, 1, 0}},
                                              {"radius", 0.5}}),
                              "Add cone"));
        QVERIFY(!doc.json()["objects"][1].contains("top_radius"));
        PropertiesDock dock(&doc);
        dock.showObject("spike");
        auto* top = propertiesField<QDoubleSpinBox>(dock, "top_radius");
        QVERIFY(top);
        QCOMPARE(top->value(), 0.0);
        top->setValue(0.25);  // a truncated cone
        QCOMPARE(doc.json()["objects"][1]["top_radius"].get<double>(), 0.25);
    }

    void aRenameAndItsUndoKeepTheSelectionOnTheObject() {
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        SceneDock scene(&doc);
        PropertiesDock properties(&doc);
        connect(&scene, &SceneDock::objectSelected, &properties, &PropertiesDock::showObject);
        QSignalSpy selected(&scene, &SceneDock::objectSelected);
        scene.selectObject("ball");
        QCOMPARE(selected.count(), 1);
        QVERIFY(scene.model()->renameObject(scene.model()->indexOf({0}), "orb"));
        QCOMPARE(selected.count(), 2);
        QCOMPARE(selected.last().at(0).toString(), QString("orb"));
        QTRY_COMPARE(propertiesField<QLineEdit>(properties, "Name")->text(), QString("orb"));
        doc.undoStack()->undo();
        QCOMPARE(selected.last().at(0).toString(), QString("ball"));
        QTRY_COMPARE(propertiesField<QLineEdit>(properties, "Name")->text(), QString("ball"));
        QCOMPARE(scene.selectedPath(), ObjectPath{0});
    }

    void ctrlZInAFieldUndoesTheSceneUnlessTheFieldHoldsTyping() {
        // Enter commits a typed radius and leaves the focus in the field; Ctrl+Z there is the
        // scene's undo, Ctrl+Shift+Z its redo. While the field holds typing not yet
        // committed, the keys are the field's own, as in any text field.
        MainWindow window;
        QVERIFY(showTheBall(window));
        QUndoStack* undo = window.document()->undoStack();
        auto radiusNow = [&] { return ballRadius(window); };
        const double before = radiusNow();
        auto field = [&] { return radiusField(window); };
        QApplication::setActiveWindow(&window);
        QDoubleSpinBox* radius = field();
        QVERIFY(radius);
        radius->setFocus(Qt::TabFocusReason);
        QTRY_VERIFY(radius->hasFocus());
        radius->selectAll();
        QTest::keyClicks(radius, "0.7");
        QTest::keyClick(radius, Qt::Key_Z, Qt::ControlModifier);  // the typing's own undo
        QCOMPARE(undo->index(), 0);
        QCOMPARE(radiusNow(), before);
        radius->selectAll();
        QTest::keyClicks(radius, "0.7");
        QTest::keyClick(radius, Qt::Key_Return);
        QCOMPARE(radiusNow(), 0.7);
        QCOMPARE(undo->index(), 1);
        QTest::keyClick(QApplication::focusWidget(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(undo->index(), 0);
        QCOMPARE(radiusNow(), before);
        QTRY_COMPARE(field()->value(), before);  // the dock shows the scene's value again
        // The dock built its fields anew, and the focus is in the new radius field.
        QTRY_COMPARE(QApplication::focusWidget(), static_cast<QWidget*>(field()));
        QTest::keyClick(QApplication::focusWidget(), Qt::Key_Z,
                        Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(undo->index(), 1);
        QCOMPARE(radiusNow(), 0.7);
    }

    void aValueTypedBeforeDuplicateIsCommittedFirst() {
        // The Scene panel's buttons took no focus on a click, so the typed 2 was never
        // committed: the copy had the old radius, and the typing was lost (the UX review).
        MainWindow window;
        QVERIFY(showTheBall(window));
        QApplication::setActiveWindow(&window);
        QDoubleSpinBox* radius = radiusField(window);
        QVERIFY(radius);
        radius->setFocus(Qt::TabFocusReason);
        QTRY_VERIFY(radius->hasFocus());
        radius->selectAll();
        QTest::keyClicks(radius, "2");
        QToolButton* duplicate = nullptr;
        for (auto* b : window.sceneDock()->findChildren<QToolButton*>())
            if (b->text() == "Duplicate")
                duplicate = b;
        QVERIFY(duplicate);
        QTest::mouseClick(duplicate, Qt::LeftButton);
        const auto& objects = window.document()->description().objects;
        QCOMPARE(objects.size(), std::size_t(2));
        QCOMPARE(std::get<SphereDesc>(objects[0].shape).radius, 2.0);
        QCOMPARE(std::get<SphereDesc>(objects[1].shape).radius, 2.0);
    }

    void aRunOfStepsIsOneUndoStepAndTheWheelPassesAnUnfocusedField() {
        // Scrolling a panel over a field it has not focused scrolls the panel and leaves
        // the scene alone. Arrow keys (and the wheel, once focused) step the field, and
        // a run of steps is one undo step; a step after a pause is a step of its own.
        MainWindow window;
        QVERIFY(showTheBall(window));
        QUndoStack* undo = window.document()->undoStack();
        auto radiusNow = [&] { return ballRadius(window); };
        const double before = radiusNow();
        QDoubleSpinBox* radius = radiusField(window);
        QVERIFY(radius);
        const double step = radius->singleStep();
        auto wheel = [&] {
            QWheelEvent e(QPointF(5, 5), radius->mapToGlobal(QPointF(5, 5)), QPoint(),
                          QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
            QApplication::sendEvent(radius, &e);
            return e.isAccepted();
        };
        QVERIFY(!radius->hasFocus());
        QVERIFY(!wheel());  // left to the panel under it
        QCOMPARE(radiusNow(), before);
        QCOMPARE(undo->index(), 0);

        QApplication::setActiveWindow(&window);
        radius->setFocus(Qt::TabFocusReason);
        QTRY_VERIFY(radius->hasFocus());
        for (int k = 0; k < 3; ++k) QTest::keyClick(radius, Qt::Key_Up);
        QVERIFY(wheel());
        QCOMPARE(undo->index(), 1);
        QCOMPARE(radiusNow(), radius->value());
        QVERIFY(std::fabs(radiusNow() - (before + 4 * step)) < 1e-9);
        QTest::qWait(kStepPauseMs + 200);
        QTest::keyClick(radius, Qt::Key_Down);
        QCOMPARE(undo->index(), 2);
        undo->undo();
        QVERIFY(std::fabs(radiusNow() - (before + 4 * step)) < 1e-9);
        undo->undo();
        QCOMPARE(radiusNow(), before);
    }

    void ctrlZInANotesTextUndoesTheSceneOnceApplied() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        QUndoStack* undo = window.document()->undoStack();
        QVERIFY(window.annotationsDock()->addNote("first", QString(), Vec3(0.0)));
        const auto textNow = [&] {
            return QString::fromStdString(window.document()->description().annotations.back().text);
        };
        const int added = undo->index();
        for (QWidget* w = window.annotationsDock(); w; w = w->parentWidget())
            if (auto* dock = qobject_cast<QDockWidget*>(w))
                dock->raise();
        QApplication::setActiveWindow(&window);
        auto* text = window.annotationsDock()->findChild<QPlainTextEdit*>();
        QVERIFY(text);
        text->setFocus(Qt::TabFocusReason);
        QTRY_VERIFY(text->hasFocus());
        text->moveCursor(QTextCursor::End);
        QTest::keyClicks(text, " note");
        QTest::keyClick(text, Qt::Key_Z, Qt::ControlModifier);  // the typing's own undo
        QCOMPARE(text->toPlainText(), QString("first"));
        QCOMPARE(undo->index(), added);
        QTest::keyClicks(text, " note");
        QVERIFY(window.annotationsDock()->commitText());  // Apply text
        QCOMPARE(textNow(), QString("first note"));
        QCOMPARE(undo->index(), added + 1);
        QTest::keyClick(QApplication::focusWidget(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(undo->index(), added);  // the scene's undo
        QCOMPARE(textNow(), QString("first"));
        QTRY_COMPARE(text->toPlainText(), QString("first"));
        QTest::keyClick(QApplication::focusWidget(), Qt::Key_Z,
                        Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(undo->index(), added + 1);
        QCOMPARE(textNow(), QString("first note"));
    }

    void aNoteOnAnUnnamedObjectNamesItInTheSameStep() {
        // A note names the object it is pinned to; an unnamed one goes by its render name,
        // which no note can hold. It is named after its type, in the note's own step.
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        StudioDocument* doc = window.document();
        QVERIFY(doc->applyEdit(renameObjectPatch(doc->scene(), {0}, ""), "unname"));
        const int steps = doc->undoStack()->count();
        window.selectObject("objects[0]");
        QCOMPARE(window.sceneDock()->selectedPath(), ObjectPath{0});
        QSignalSpy selected(window.sceneDock(), &SceneDock::objectSelected);
        QVERIFY(window.annotationsDock()->addNote("on the ball", "objects[0]", Vec3(0.0)));
        QCOMPARE(doc->undoStack()->count(), steps + 1);
        QCOMPARE(doc->description().objects[0].name, std::string("sphere"));
        QCOMPARE(doc->description().annotations.back().object, std::string("sphere"));
        QVERIFY(doc->undoStack()->undoText().contains("sphere"));
        // The selection follows the object to its new name.
        QCOMPARE(window.sceneDock()->selectedPath(), ObjectPath{0});
        QVERIFY(!selected.isEmpty());
        QCOMPARE(selected.last().at(0).toString(), QString("sphere"));
        doc->undoStack()->undo();
        QVERIFY(doc->description().objects[0].name.empty());
        QCOMPARE(doc->description().annotations.size(), size_t(1));  // the scene's own
    }

    void aNoteOnTheSelectionWaitsForOne() {
        // "Note on selection" with nothing selected would do nothing: it is disabled, and
        // says why, until an object is selected.
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        QPushButton* onSelection = nullptr;
        for (auto* b : window.annotationsDock()->findChildren<QPushButton*>())
            if (b->text() == "Note on selection")
                onSelection = b;
        QVERIFY(onSelection);
        window.selectObject(QString());
        QVERIFY(!onSelection->isEnabled());
        QCOMPARE(onSelection->toolTip(), QString("Select an object first"));
        QVERIFY(window.selectObject("ball"));
        QVERIFY(onSelection->isEnabled());
        const size_t notes = window.document()->description().annotations.size();
        onSelection->click();
        QCOMPARE(window.document()->description().annotations.size(), notes + 1);
        QCOMPARE(window.document()->description().annotations.back().object, std::string("ball"));
        QVERIFY(!window.selectObject("no such object"));
    }

    void theSceneTreeTakesDelAndCtrlD() {
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        SceneDock scene(&doc);
        scene.show();
        QVERIFY(QTest::qWaitForWindowExposed(&scene));
        scene.selectObject("ball");
        QApplication::setActiveWindow(&scene);
        scene.view()->setFocus();
        QTRY_VERIFY(scene.view()->hasFocus());
        QTest::keyClick(scene.view(), Qt::Key_D, Qt::ControlModifier);
        QCOMPARE(doc.description().objects.size(), size_t(2));
        QTest::keyClick(scene.view(), Qt::Key_Delete);
        QCOMPARE(doc.description().objects.size(), size_t(1));
        QCOMPARE(doc.undoStack()->count(), 2);
    }

    void theEditMenuDuplicatesDeletesAndRenamesTheSelectedObject() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        QMenu* edit = nullptr;
        for (QAction* a : window.menuBar()->actions())
            if (a->text() == "&Edit")
                edit = a->menu();
        QVERIFY(edit);
        QMap<QString, QAction*> actions;
        for (QAction* a : edit->actions()) actions[a->text()] = a;
        QAction* duplicate = actions.value("D&uplicate Object");
        QAction* remove = actions.value("&Delete Object");
        QAction* rename = actions.value("Re&name Object");
        QVERIFY(duplicate && remove && rename);
        QCOMPARE(duplicate->shortcut(), QKeySequence(tr("Ctrl+D")));
        QCOMPARE(remove->shortcut(), QKeySequence(QKeySequence::Delete));
        QCOMPARE(rename->shortcut(), QKeySequence(Qt::Key_F2));
        SceneDock* scene = window.sceneDock();
        scene->selectObject(QString());
        QVERIFY(!duplicate->isEnabled() && !remove->isEnabled() && !rename->isEnabled());

        scene->selectObject("ball");
        QVERIFY(duplicate->isEnabled() && remove->isEnabled() && rename->isEnabled());
        duplicate->trigger();  // as the menu does: on the tree's selection, wherever the focus
        QCOMPARE(window.document()->description().objects.size(), size_t(2));
        rename->trigger();
        auto* editor = qobject_cast<QLineEdit*>(QApplication::focusWidget());
        QVERIFY2(editor && scene->view()->isAncestorOf(editor), "Rename opened no editor");
        editor->selectAll();
        QTest::keyClicks(editor, "marble");
        QTest::keyClick(editor, Qt::Key_Return);
        QTRY_VERIFY(findObjectByName(window.document()->description(), "marble"));
        remove->trigger();
        QCOMPARE(window.document()->description().objects.size(), size_t(1));
        QVERIFY(!findObjectByName(window.document()->description(), "marble"));
        QCOMPARE(window.document()->undoStack()->count(), 3);
    }

    void panelsRebuildOnlyForWhatTheyShow() {
        // A slider step on one part of the scene must not rebuild the panels that show
        // other parts (on the museum each rebuild cost the GUI thread milliseconds), and a
        // panel must still follow every change of what it shows, its own edits' undo
        // included.
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openFile(kScenes + "museum.json", false));
        StudioDocument* doc = window.document();
        window.sceneDock()->selectObject("bench_1");
        QPointer<QLineEdit> nameField;
        QTRY_VERIFY((nameField = window.findChild<PropertiesDock*>()->findChild<QLineEdit*>()));
        QCOMPARE(nameField->text(), QString("bench_1"));
        MaterialsDock* materials = window.materialsDock();
        materials->selectMaterial("bronze");
        const auto mark = [&] { materials->list()->item(0)->setData(Qt::UserRole + 7, 1); };
        const auto marked = [&] {
            return materials->list()->item(0)->data(Qt::UserRole + 7).isValid();
        };
        mark();

        // A light's colour: neither Properties nor the materials list is built anew.
        QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/lights/0/color", vec3Json(Vec3(0.3))),
                               "light"));
        QApplication::processEvents();
        QVERIFY(nameField);
        QVERIFY(marked());

        // A material's value from elsewhere (a script, an undo): the Materials panel shows it.
        QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/materials/bronze/roughness", 0.61),
                               "roughness"));
        QCOMPARE(materials->roughness()->field()->value(), 0.61);
        QVERIFY(!marked());
        QVERIFY(nameField);  // bench_1 shows no material's values

        // The panel's own edit, then its undo: the field goes back with the scene.
        mark();
        materials->roughness()->field()->setValue(0.33);
        QCOMPARE(doc->description().materials.at("bronze").roughness, 0.33);
        QVERIFY(marked());  // its own edit: the field shows it already
        doc->undoStack()->undo();
        QCOMPARE(doc->description().materials.at("bronze").roughness, 0.61);
        QCOMPARE(materials->roughness()->field()->value(), 0.61);

        // The shown object moved from elsewhere: Properties is built anew, with its values.
        const ObjectPath bench = *findObjectByName(doc->description(), "bench_1");
        QVERIFY(
            doc->applyEdit(setValuePatch(doc->json(), objectPointer(bench) + "/transform/translate",
                                         vec3Json(Vec3(1.0, 0.0, 2.0))),
                           "move"));
        QApplication::processEvents();
        QTRY_VERIFY(!nameField);
    }

    void aFailedUndoLeavesTheSceneModified() {
        // A textured scene in a folder of its own; its texture goes after an edit, so that
        // the undo's parse of the scene is refused. (A camera move's undo would succeed: it
        // validates the camera alone, and the camera names no file.)
        QTemporaryDir dir;
        QVERIFY(QDir(dir.path()).mkpath("textures"));
        QVERIFY(QFile::copy(kScenes + "textures.json", dir.filePath("textures.json")));
        for (const QString& t : QDir(kScenes + "textures").entryList(QDir::Files))
            QVERIFY(QFile::copy(kScenes + "textures/" + t, dir.filePath("textures/" + t)));
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(dir.filePath("textures.json"), &error), qPrintable(error));
        const std::string material = doc.description().materials.begin()->first;
        QVERIFY(doc.applyEdit(
            setValuePatch(doc.json(), "/materials/" + pointerToken(material) + "/roughness", 0.37),
            "Roughness"));
        const std::string edited = doc.scene().text();
        QVERIFY(QDir(dir.filePath("textures")).removeRecursively());
        QSignalSpy errors(&doc, &StudioDocument::errorOccurred);
        doc.undoStack()->undo();
        QCOMPARE(errors.count(), 1);
        QVERIFY(errors.at(0).at(0).toString().startsWith("Undo failed"));
        QCOMPARE(doc.scene().text(), edited);       // the edit is still there ...
        QVERIFY(doc.isModified());                  // ... and still unsaved
        QTRY_COMPARE(doc.undoStack()->count(), 0);  // a history that no longer fits
        QVERIFY(doc.isModified());
        QVERIFY(!doc.undoStack()->canRedo());
    }

    void aNotesLabelCutsItsTextByCharacters() {
        // 40 characters of the note's text, not 40 bytes: a cut through "é" gave an
        // invalid label.
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        AnnotationsDock notes(&doc);
        const QString text = QString(39, QLatin1Char('a')) + QString::fromUtf8("éé and more");
        QVERIFY(notes.addNote(text, "ball", Vec3(0.0)));
        const QString label = notes.list()->item(notes.list()->count() - 1)->text();
        QVERIFY2(label.endsWith(QString(39, QLatin1Char('a')) + QString::fromUtf8("é")),
                 qPrintable(label));
        QVERIFY(!label.contains(QChar::ReplacementCharacter));
    }

    void theStatisticsForgetTheLastEditWhenAnotherSceneOpens() {
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        RenderStats s;
        s.edit = EditSummary{};
        s.edit->kind = "material";
        window.setRenderStats(s);
        QVERIFY(window.statsDock()->text().contains("Last edit"));
        QVERIFY(window.openFile(kScenes + "csg.json", false));
        QVERIFY(!window.statsDock()->text().contains("Last edit"));
    }

    void typedNoteTextSurvivesOtherEditsAndIsCommittedOnLeaving() {
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(kScenes + "sphere.json", &error), qPrintable(error));
        AnnotationsDock notes(&doc);
        notes.show();
        QVERIFY(QTest::qWaitForWindowExposed(&notes));
        QVERIFY(notes.addNote("first", "ball", Vec3(0.0)));
        QVERIFY(notes.addNote("second", QString(), Vec3(1.0)));
        auto* text = notes.findChild<QPlainTextEdit*>();
        QVERIFY(text);
        QApplication::setActiveWindow(&notes);
        text->setFocus(Qt::MouseFocusReason);
        QTRY_VERIFY(text->hasFocus());
        text->selectAll();
        QTest::keyClicks(text, "typed, not applied");
        QVERIFY(notes.hasUncommittedText());
        // Another dock's edit refreshes this one: the typed text stays.
        QVERIFY(doc.applyEdit(
            setValuePatch(doc.json(), "/settings/ambient", Json::array({0.1, 0.1, 0.1})),
            "Ambient"));
        QCOMPARE(text->toPlainText(), QString("typed, not applied"));
        // Another note shown: the text goes into the note it was typed into.
        const int n = int(doc.description().annotations.size());
        notes.list()->setCurrentRow(n - 2);
        QCOMPARE(QString::fromStdString(doc.description().annotations[size_t(n - 1)].text),
                 QString("typed, not applied"));
        QCOMPARE(text->toPlainText(), QString("first"));
        QVERIFY(!notes.hasUncommittedText());
        // Leaving the field commits too, as one undoable step.
        text->setFocus(Qt::MouseFocusReason);
        QTRY_VERIFY(text->hasFocus());
        text->selectAll();
        QTest::keyClicks(text, "edited");
        const int steps = doc.undoStack()->count();
        notes.list()->setFocus(Qt::MouseFocusReason);
        QTRY_VERIFY(!text->hasFocus());
        QCOMPARE(QString::fromStdString(doc.description().annotations[size_t(n - 2)].text),
                 QString("edited"));
        QCOMPARE(doc.undoStack()->count(), steps + 1);
        doc.undoStack()->undo();
        QCOMPARE(QString::fromStdString(doc.description().annotations[size_t(n - 2)].text),
                 QString("first"));
        QCOMPARE(text->toPlainText(), QString("first"));
    }
};

QTEST_MAIN(StudioDocksTest)
#include "studio_docks_test.moc"
