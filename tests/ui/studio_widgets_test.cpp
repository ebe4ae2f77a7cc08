// SPDX-License-Identifier: MIT
//
// The panels' drop-down lists, sliders and colour swatches as a user handles them: the
// wheel over a control that has no focus scrolls the panel and leaves the scene alone; a
// run of a slider's key steps is one undo step; the colour dialog previews each colour it
// shows, keeps a light's brightness above 1, and changes nothing when it is accepted as it
// opened or cancelled.
#include <QApplication>
#include <QColorDialog>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <QWheelEvent>
#include <functional>

#include "edit/scene_edits.h"
#include "studio/annotations_dock.h"
#include "studio/document.h"
#include "studio/lights_dock.h"
#include "studio/main_window.h"
#include "studio/materials_dock.h"
#include "studio/properties_dock.h"
#include "studio/widgets.h"
#include "studio_files_util.h"

using namespace irt;
using namespace irt::studio;
using Json = nlohmann::json;

namespace {
using testing::readAll;
using testing::writeAll;
const QString kScenes = QStringLiteral(IRT_SOURCE_DIR "/scenes/");

/// Sends one notch of the wheel to `w`; whether it took the event (else its parent does).
bool wheelOver(QWidget* w) {
    QWheelEvent e(QPointF(5, 5), w->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, -120),
                  Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(w, &e);
    return e.isAccepted();
}

/// Runs `act` on the colour dialog once it is open (it runs its own event loop).
void whenTheColourDialogOpens(QWidget* window, std::function<void(QColorDialog*)> act) {
    auto* poll = new QTimer(window);
    QObject::connect(poll, &QTimer::timeout, window, [window, poll, act = std::move(act)] {
        if (auto* dialog = window->findChild<QColorDialog*>("colourDialog");
            dialog && dialog->isVisible()) {
            poll->stop();
            poll->deleteLater();
            act(dialog);
        }
    });
    poll->start(10);
}

Color lightColour(MainWindow& window) {
    return window.document()->description().lights.at(0).color;
}
}  // namespace

class StudioWidgetsTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void fieldsTakeWhatTheSceneFormatTakes() {
        // Fields held ±1e6 (colours 1e3) where the loader takes colours to 1e15: a radius
        // of 5e6 showed 1000000 and one step wrote about that, and a lamp of colour 5000
        // could be neither shown nor typed (the UX review).
        Vec3Edit position;
        position.setValue(Vec3(5e6, -5e6, 1.0));
        auto fields = position.findChildren<QDoubleSpinBox*>();
        QCOMPARE(fields.size(), 3);
        QCOMPARE(fields[0]->value(), 5e6);
        QCOMPARE(fields[1]->value(), -5e6);
        ColorEdit lamp;
        lamp.setValue(Color(5000.0, 2.0e14, 1.0));
        auto colour = lamp.findChildren<QDoubleSpinBox*>();
        QCOMPARE(colour.size(), 3);
        QCOMPARE(colour[0]->value(), 5000.0);
        QCOMPARE(colour[1]->value(), 2.0e14);
        QCOMPARE(colour[0]->maximum(), kMaxColor);
        // The range's ends do not widen a field past what -99999.999999 takes.
        QDoubleSpinBox* wide = makeNumberField(-kFieldLimit, kFieldLimit, nullptr);
        QDoubleSpinBox* narrow = makeNumberField(-99999.999999, 99999.999999, nullptr);
        QVERIFY(wide->sizeHint().width() <= narrow->sizeHint().width());
        QVERIFY(wide->minimumSizeHint().width() <= narrow->minimumSizeHint().width());
        delete wide;
        delete narrow;
    }

    void theWheelPassesAnUnfocusedDropDown() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openFile(kScenes + "csg.json", false));
        QVERIFY(window.selectObject("lens"));
        QUndoStack* undo = window.document()->undoStack();
        // Every drop-down of the panels is one that waits for the focus.
        const auto lists = window.findChildren<QComboBox*>();
        QVERIFY(!lists.isEmpty());
        for (QComboBox* list : lists)
            QVERIFY2(qobject_cast<ChoiceField*>(list), qPrintable(list->objectName()));

        auto* material = window.findChild<PropertiesDock*>()->findChild<QComboBox*>();
        QVERIFY(material && material->count() > 1);
        const std::string before = window.document()->description().objects.at(1).material;
        QVERIFY(!material->hasFocus());
        QVERIFY(!wheelOver(material));  // left to the panel, which scrolls
        QCOMPARE(window.document()->description().objects.at(1).material, before);
        QCOMPARE(undo->count(), 0);

        QComboBox* type = window.lightsDock()->type();
        const int typeBefore = type->currentIndex();
        QVERIFY(!wheelOver(type));
        QCOMPARE(type->currentIndex(), typeBefore);
        QCOMPARE(undo->count(), 0);

        // Once the user has put the focus there, the wheel chooses, as in any list.
        QApplication::setActiveWindow(&window);
        material->setFocus(Qt::TabFocusReason);
        QTRY_VERIFY(material->hasFocus());
        QVERIFY(wheelOver(material));
        QCOMPARE(undo->count(), 1);
        QVERIFY(window.document()->description().objects.at(1).material != before);
    }

    void aSliderTakesTheWheelOnlyFocusedAndARunOfStepsIsOneUndoStep() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openFile(kScenes + "csg.json", false));
        MaterialsDock* materials = window.materialsDock();
        QUndoStack* undo = window.document()->undoStack();
        const QString name = materials->currentMaterial();
        QVERIFY(!name.isEmpty());
        auto roughness = [&] {
            return window.document()->description().materials.at(name.toStdString()).roughness;
        };
        const double before = roughness();
        QSlider* slider = materials->roughness()->slider();
        QVERIFY(!slider->hasFocus());
        QVERIFY(!wheelOver(slider));
        QCOMPARE(roughness(), before);
        QCOMPARE(undo->count(), 0);

        QApplication::setActiveWindow(&window);
        slider->setFocus(Qt::TabFocusReason);
        QTRY_VERIFY(slider->hasFocus());
        for (int k = 0; k < 5; ++k) QTest::keyClick(slider, Qt::Key_Right);
        QVERIFY(wheelOver(slider));
        QVERIFY(roughness() != before);
        QCOMPARE(undo->count(), 1);
        QTest::qWait(kStepPauseMs + 200);
        QTest::keyClick(slider, Qt::Key_Left);
        QCOMPARE(undo->count(), 2);
        undo->undo();
        undo->undo();
        QCOMPARE(roughness(), before);
    }

    void aGestureBackWhereItBeganLeavesNoStep() {
        // Also from and back to a default value, which the scene's JSON leaves out: the
        // steps add the key and remove it again.
        StudioDocument doc;
        doc.newScene();
        QVERIFY(!doc.json().contains("settings") || !doc.json()["settings"].contains("ambient"));
        const auto ambient = [&](double v) {
            return setValuePatch(doc.json(), "/settings/ambient", Json::array({v, v, v}));
        };
        QVERIFY(doc.applyEdit(ambient(0.5), "ambient", "drag#1"));
        QVERIFY(doc.applyEdit(ambient(0.4), "ambient", "drag#1"));
        QCOMPARE(doc.undoStack()->count(), 1);
        QVERIFY(doc.isModified());
        QVERIFY(doc.applyEdit(ambient(0.0), "ambient", "drag#1"));
        QCOMPARE(doc.undoStack()->count(), 0);
        QVERIFY(!doc.isModified());

        // Back where it began only in the middle: the step stays, at its end value.
        QVERIFY(doc.applyEdit(ambient(0.5), "ambient", "drag#2"));
        QVERIFY(doc.applyEdit(ambient(0.0), "ambient", "drag#2"));
        QVERIFY(doc.applyEdit(ambient(0.3), "ambient", "drag#3"));
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.description().settings.ambient, Color(0.3));
        doc.undoStack()->undo();
        QCOMPARE(doc.description().settings.ambient, Color(0.0));
    }

    void pinnedToOffersTheObjectsThereAreNow() {
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        StudioDocument* doc = window.document();
        AnnotationsDock* notes = window.annotationsDock();
        QVERIFY(notes->addNote("first", QString(), Vec3(0.0)));
        auto* pinned = notes->findChild<QComboBox*>("pinnedTo");
        QVERIFY(pinned);
        QVERIFY(pinned->findData(QString("ball")) >= 0);
        QVERIFY(doc->applyEdit(addObjectPatch(doc->json(), {},
                                              {{"type", "sphere"},
                                               {"name", "moon"},
                                               {"center", {2, 0, 0}},
                                               {"radius", 0.2},
                                               {"material", "shiny_red"}}),
                               "add moon"));
        QVERIFY(pinned->findData(QString("moon")) >= 0);
        QVERIFY(doc->applyEdit(setValuePatch(doc->json(), "/objects/0/name", "globe"), "rename"));
        QCOMPARE(pinned->findData(QString("ball")), -1);
        QVERIFY(pinned->findData(QString("globe")) >= 0);
        doc->undoStack()->undo();
        doc->undoStack()->undo();
        QCOMPARE(pinned->findData(QString("moon")), -1);
        QVERIFY(pinned->findData(QString("ball")) >= 0);
    }

    void theColourDialogKeepsBrightnessAndChangesNothingUnasked() {
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        StudioDocument* doc = window.document();
        QVERIFY(doc->applyEdit(
            setValuePatch(doc->json(), "/lights/0/color", Json::array({4.0, 2.0, 0.22})),
            "bright light"));
        QUndoStack* undo = doc->undoStack();
        const int start = undo->count();
        LightsDock* lights = window.lightsDock();
        lights->list()->setCurrentRow(0);
        auto* swatch = lights->color()->findChild<QToolButton*>();
        QVERIFY(swatch);
        const Color bright(4.0, 2.0, 0.22);
        QCOMPARE(lightColour(window), bright);

        // OK on the colour it opened with: nothing changes, not even by rounding.
        whenTheColourDialogOpens(&window, [](QColorDialog* d) { d->accept(); });
        swatch->click();
        QCOMPARE(lightColour(window), bright);
        QCOMPARE(undo->count(), start);

        // A colour shown is applied at once; Cancel puts the colour back, and no step is
        // left behind.
        Color previewed(0.0);
        whenTheColourDialogOpens(&window, [&](QColorDialog* d) {
            d->setCurrentColor(QColor(255, 255, 255));
            previewed = lightColour(window);
            d->reject();
        });
        swatch->click();
        QCOMPARE(previewed, Color(4.0, 4.0, 4.0));  // white, as bright as the light was
        QCOMPARE(lightColour(window), bright);
        QCOMPARE(undo->count(), start);

        // A colour picked keeps the light's brightness: the dialog picks hue and shade.
        whenTheColourDialogOpens(&window, [](QColorDialog* d) {
            d->setCurrentColor(QColor(255, 0, 0));
            d->setCurrentColor(QColor(0, 0, 255));
            d->accept();
        });
        swatch->click();
        QCOMPARE(lightColour(window), Color(0.0, 0.0, 4.0));
        QCOMPARE(undo->count(), start + 1);  // the whole dialog is one step
        undo->undo();
        QCOMPARE(lightColour(window), bright);
    }

    void aColourDialogOpenWhenAnotherSceneReplacesTheDocumentChangesNothingOfIt() {
        // A reload (the file changed on disk) while the dialog is open: its colours, and
        // Cancel's colour to put back, went to whatever light the panel showed then (the
        // studio review). The dialog closes instead, and the new scene is as loaded.
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kScenes + "sphere.json", path));
        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openFile(path, false));
        StudioDocument* doc = window.document();
        LightsDock* lights = window.lightsDock();
        lights->list()->setCurrentRow(0);
        auto* swatch = lights->color()->findChild<QToolButton*>();
        QVERIFY(swatch);
        QCOMPARE(lightColour(window), Color(0.9, 0.9, 0.9));
        bool reloaded = false;
        whenTheColourDialogOpens(&window, [&](QColorDialog* d) {
            d->setCurrentColor(QColor(255, 0, 0));  // shown at once, on the open scene
            QByteArray theirs = readAll(path);
            theirs.replace("\"color\": [0.9, 0.9, 0.9]", "\"color\": [0.3, 0.3, 0.3]");
            QString error;
            reloaded = writeAll(path, theirs) && doc->open(path, &error);
            if (d->isVisible()) {  // not closed: a preview, then Cancel, as a user might
                d->setCurrentColor(QColor(0, 255, 0));
                d->reject();
            }
        });
        swatch->click();
        QVERIFY(reloaded);
        QCOMPARE(lightColour(window), Color(0.3, 0.3, 0.3));
        QCOMPARE(doc->undoStack()->count(), 0);
        QVERIFY(!doc->isModified());
    }
};

QTEST_MAIN(StudioWidgetsTest)
#include "studio_widgets_test.moc"
