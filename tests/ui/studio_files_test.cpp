// SPDX-License-Identifier: MIT
//
// The studio's files: save, load and save again is byte-stable with annotations and views;
// a bad file shows its error and leaves the open scene untouched; the main window shows a
// rendered preview and exports it; the save dialogs add the extension; a number or a name
// typed and not entered is saved and asked about. Recovery is in studio_recovery_test.cpp.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QTreeView>

#include "image/image.h"
#include "studio/annotations_dock.h"
#include "studio/log_dock.h"
#include "studio/main_window.h"
#include "studio/materials_dock.h"
#include "studio/properties_dock.h"
#include "studio/scene_dock.h"
#include "studio/stats_dock.h"
#include "studio/widgets.h"
#include "studio_files_util.h"

using namespace irt;
using namespace irt::studio;

namespace {
const QString& kScenes = testing::kSceneDir;
using testing::answerNextQuestion;
using testing::readAll;
using testing::writeAll;

/// Opens `path` in `window`, shown and active, so that fields take the focus.
bool openActive(MainWindow& window, const QString& path) {
    if (!window.openFile(path, false))
        return false;
    window.show();
    window.activateWindow();
    return QTest::qWaitForWindowActive(&window);
}

/// Brings the dock holding `widget` to the front of its tabs.
void raiseDockOf(QWidget* widget) {
    for (QWidget* w = widget; w; w = w->parentWidget())
        if (auto* dock = qobject_cast<QDockWidget*>(w))
            dock->raise();
}

}  // namespace

class StudioFilesTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void saveLoadSaveIsByteStable() {
        QTemporaryDir dir;
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "sphere.json", &error));
        AnnotationsDock notes(&doc);
        const size_t n0 = doc.description().annotations.size();
        QVERIFY(notes.addNote("pinned",
                              QString::fromStdString(doc.description().objects[0].name.empty()
                                                         ? std::string()
                                                         : doc.description().objects[0].name),
                              Vec3(1, 2, 3)));
        QVERIFY(notes.addNote("at a point", QString(), Vec3(0.5, 0.25, -1)));
        QVERIFY(notes.saveCurrentView());
        QCOMPARE(doc.description().annotations.size(), n0 + 2);
        QCOMPARE(doc.description().annotations[n0 + 1].view, std::string("view"));

        const QString a = dir.filePath("a.json"), b = dir.filePath("b.json");
        QVERIFY2(doc.saveAs(a, &error), qPrintable(error));
        QVERIFY(!doc.isModified());
        StudioDocument again;
        QVERIFY2(again.open(a, &error), qPrintable(error));
        QVERIFY(again.saveAs(b, &error));
        QCOMPARE(readAll(a), readAll(b));
        QVERIFY(!readAll(a).isEmpty());
        QCOMPARE(again.description().annotations.size(), n0 + 2);
        QCOMPARE(again.description().annotations[n0 + 1].position,
                 std::optional<Vec3>(Vec3(0.5, 0.25, -1)));
        QCOMPARE(again.description().views.size(), doc.description().views.size());
    }

    void saveAsElsewhereAnnouncesTheTexturesItNowNames() {
        // Saved into another folder, the scene's textures resolve there: the viewport must
        // render that description, not keep the old folder's files until the next edit.
        QTemporaryDir dir;
        QVERIFY(QDir().mkpath(dir.filePath("textures")));
        for (const char* name : {"landscape.png", "uvgrid.png", "wood.png"})
            QVERIFY(QFile::copy(kScenes + "textures/" + name, dir.filePath("textures/") + name));
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "textures.json", &error));
        QSignalSpy changed(&doc, &StudioDocument::changed);
        QVERIFY2(doc.saveAs(dir.filePath("moved.json"), &error), qPrintable(error));
        QCOMPARE(changed.count(), 1);
        QCOMPARE(changed.at(0).at(0).toBool(), false);
        const std::filesystem::path wood = doc.description().textures.at("wood").resolvedPath;
        QCOMPARE(QString::fromStdString(wood.parent_path().parent_path().string()),
                 QDir(dir.path()).canonicalPath());
        // Another name in the same folder: the files resolve as they did, nothing to redo.
        QVERIFY2(doc.saveAs(dir.filePath("renamed.json"), &error), qPrintable(error));
        QCOMPARE(changed.count(), 1);
    }

    void saveAsIntoAnotherFolderTakesTheTexturesAlong() {
        // A scene reads textures only from its own folder: Save As elsewhere copies them.
        QTemporaryDir dir;
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "textures.json", &error));
        QSignalSpy messages(&doc, &StudioDocument::message);
        QVERIFY2(doc.saveAs(dir.filePath("moved.json"), &error), qPrintable(error));
        for (const char* name : {"landscape.png", "uvgrid.png", "wood.png"})
            QCOMPARE(readAll(dir.filePath("textures/") + name),
                     readAll(kScenes + "textures/" + name));
        QCOMPARE(messages.count(), 4);  // three copies and "Saved"
        const std::filesystem::path wood = doc.description().textures.at("wood").resolvedPath;
        QCOMPARE(QString::fromStdString(wood.parent_path().parent_path().string()),
                 QDir(dir.path()).canonicalPath());

        // A different image where one would go: refused, with nothing copied or written.
        QTemporaryDir other;
        QVERIFY(QDir().mkpath(other.filePath("textures")));
        QVERIFY(QFile::copy(kScenes + "textures/uvgrid.png", other.filePath("textures/wood.png")));
        QVERIFY(!doc.saveAs(other.filePath("again.json"), &error));
        QVERIFY2(error.contains("already exists") && error.contains("wood.png"), qPrintable(error));
        QVERIFY(!QFile::exists(other.filePath("again.json")));
        QVERIFY(!QFile::exists(other.filePath("textures/landscape.png")));
        QCOMPARE(doc.filePath(), dir.filePath("moved.json"));
        QCOMPARE(doc.description().textures.at("wood").resolvedPath, wood);
    }

    void saveAsIntoAnotherFolderKeepsTheUndoHistorysTexturesToo() {
        // wood's image replaced, another edit, then Save As elsewhere: only the images the
        // scene named then went along, and the undo back to wood.png failed on the missing
        // file and cleared the whole history (the studio review).
        QTemporaryDir dir;
        StudioDocument doc;
        QString error;
        QVERIFY(doc.open(kScenes + "textures.json", &error));
        QVERIFY(doc.applyEdit(Json::array({{{"op", "replace"},
                                            {"path", "/textures/wood/file"},
                                            {"value", "textures/night.png"}}}),
                              "Replace texture"));
        QVERIFY(doc.applyEdit(
            Json::array({{{"op", "replace"}, {"path", "/settings/width"}, {"value", 100}}}),
            "Width"));
        QSignalSpy messages(&doc, &StudioDocument::message);
        QSignalSpy errors(&doc, &StudioDocument::errorOccurred);
        QVERIFY2(doc.saveAs(dir.filePath("moved.json"), &error), qPrintable(error));
        QCOMPARE(readAll(dir.filePath("textures/wood.png")),
                 readAll(kScenes + "textures/wood.png"));
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QCOMPARE(errors.count(), 0);
        QCOMPARE(doc.description().textures.at("wood").file, "textures/wood.png");
        QCOMPARE(QString::fromStdString(
                     doc.description().textures.at("wood").resolvedPath.parent_path().string()),
                 QDir(dir.filePath("textures")).canonicalPath());
        QCOMPARE(doc.undoStack()->count(), 2);  // both redoable still
        doc.undoStack()->redo();
        doc.undoStack()->redo();
        QCOMPARE(errors.count(), 0);
        QVERIFY(!doc.isModified());  // back at the state just saved

        // An image the history names that has gone since is left out, and said so: the save
        // itself goes ahead.
        QTemporaryDir source, target;
        QVERIFY(QFile::copy(kScenes + "textures/wood.png", source.filePath("a.png")));
        QVERIFY(QFile::copy(kScenes + "textures/uvgrid.png", source.filePath("b.png")));
        QVERIFY(writeAll(source.filePath("s.json"), R"({"format": "irt-scene", "version": 1,
            "textures": {"t": {"file": "a.png"}}, "materials": {"m": {"texture": "t"}},
            "objects": []})"));
        StudioDocument other;
        QVERIFY2(other.open(source.filePath("s.json"), &error), qPrintable(error));
        QVERIFY(other.applyEdit(
            Json::array({{{"op", "replace"}, {"path", "/textures/t/file"}, {"value", "b.png"}}}),
            "Replace texture"));
        QVERIFY(QFile::remove(source.filePath("a.png")));
        QSignalSpy said(&other, &StudioDocument::message);
        QVERIFY2(other.saveAs(target.filePath("s.json"), &error), qPrintable(error));
        QVERIFY(QFile::exists(target.filePath("b.png")));
        QVERIFY(!QFile::exists(target.filePath("a.png")));
        bool toldOfA = false;
        for (const QList<QVariant>& m : said)
            toldOfA = toldOfA || m.at(0).toString().contains("Did not copy a.png");
        QVERIFY(toldOfA);
    }

    void aFailedSaveAsLeavesNoFolderItMadeBehind() {
        // Two images in two folders; where the second would go, a file blocks its folder.
        QTemporaryDir source, target;
        for (const char* folder : {"textures", "maps"}) {
            QVERIFY(QDir(source.path()).mkpath(folder));
            QVERIFY(QFile::copy(kScenes + "textures/wood.png",
                                source.filePath(QString(folder) + "/wood.png")));
        }
        const QString scene = source.filePath("two.json");
        {
            QFile f(scene);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(R"({"format": "irt-scene", "version": 1,
                "textures": {"a": {"file": "textures/wood.png"}, "b": {"file": "maps/wood.png"}},
                "materials": {"m": {"texture": "a"}, "n": {"texture": "b"}},
                "objects": []})");
        }
        {
            QFile blocker(target.filePath("maps"));
            QVERIFY(blocker.open(QIODevice::WriteOnly));
        }
        StudioDocument doc;
        QString error;
        QVERIFY2(doc.open(scene, &error), qPrintable(error));
        QVERIFY(!doc.saveAs(target.filePath("two.json"), &error));
        QVERIFY2(error.contains("cannot copy texture"), qPrintable(error));
        // textures/wood.png was copied first; it and the folder made for it are gone.
        QVERIFY(!QFileInfo::exists(target.filePath("textures")));
        QVERIFY(!QFileInfo::exists(target.filePath("two.json")));
        QVERIFY(QFileInfo(target.filePath("maps")).isFile());
        QCOMPARE(doc.filePath(), scene);
    }

    void aRecentFileThatIsGoneLeavesTheList() {
        QTemporaryDir dir;
        const QString gone = dir.filePath("gone.json");
        const QString kept = QFileInfo(kScenes + "sphere.json").absoluteFilePath();
        QSettings().setValue("recentFiles", QStringList{gone, kept});
        MainWindow window;
        QVERIFY(!window.openFile(gone, false));
        QCOMPARE(QSettings().value("recentFiles").toStringList(), QStringList{kept});
        QSettings().remove("recentFiles");
    }

    void badFileLeavesSceneUntouched() {
        QTemporaryDir dir;
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "csg.json", false));
        const std::string before = window.document()->scene().text();
        const QString path = window.document()->filePath();
        // An edit, so that there is unsaved work to lose.
        QVERIFY(window.setCamera([&] {
            CameraDesc c = window.document()->description().camera;
            c.fovYDeg = 30.0;
            return c;
        }()));
        const std::string edited = window.document()->scene().text();
        QVERIFY(edited != before);

        const QString bad = dir.filePath("bad.json");
        {
            QFile f(bad);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(
                "{\n  \"format\": \"irt-scene\",\n  \"version\": 1,\n  \"objects\": [\n"
                "    {\"type\": \"sphere\", \"radius\": -2}\n  ]\n}\n");
        }
        QVERIFY(!window.openFile(bad, false));
        QCOMPARE(window.document()->scene().text(), edited);
        QCOMPARE(window.document()->filePath(), path);
        QVERIFY(window.document()->isModified());
        QVERIFY(window.document()->undoStack()->canUndo());
        QVERIFY(window.logDock()->toPlainText().contains("bad.json:"));
        auto* box = window.findChild<QMessageBox*>("errorBox");
        QVERIFY(box);
        QVERIFY(box->text().contains("bad.json:5"));
        box->close();
        // Neither does a missing file.
        QVERIFY(!window.openFile(dir.filePath("missing.json"), false));
        QCOMPARE(window.document()->scene().text(), edited);
    }

    void previewRendersAndExports() {
        QTemporaryDir dir;
        MainWindow window;
        QSignalSpy shown(&window, &MainWindow::previewFrameShown);
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        QVERIFY(shown.wait(60000));
        // Frames of the start-up scene (empty: black) may come first; the sphere's frame is
        // lit. Export each frame shown until one is, or no further frame comes.
        const QString png = dir.filePath("out.png");
        double sum = 0.0;
        for (;;) {
            while (window.statsDock()->stats().width == 0) QVERIFY(shown.wait(60000));
            QVERIFY(window.exportImage(png));
            Image image = readImage(png.toStdString());
            QVERIFY(image.width() > 0);
            sum = 0.0;
            for (const auto& p : image.pixels()) sum += p.x + p.y + p.z;
            if (sum > 0.0)
                break;
            QVERIFY(shown.wait(60000));
        }
        QVERIFY(sum > 0.0);
        QVERIFY(window.exportImage(dir.filePath("out.exr")));
        QVERIFY(QFile::exists(dir.filePath("out.exr")));
    }

    void saveDialogAddsTheExtension() {
        QTemporaryDir dir;
        MainWindow window;
        auto answer = [&](const QString& name) {
            QTimer::singleShot(0, &window, [name] {
                auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
                QVERIFY(dialog);
                dialog->selectFile(name);
                static_cast<QDialog*>(dialog)->accept();  // QFileDialog's is protected
            });
        };
        answer(dir.filePath("shot"));
        QCOMPARE(window.askSavePath("Save", dir.path(), {"Scenes (*.json)"}),
                 dir.filePath("shot.json"));
        answer(dir.filePath("shot"));
        QCOMPARE(window.askSavePath("Export", dir.path(), {"PNG (*.png)", "OpenEXR (*.exr)"}),
                 dir.filePath("shot.png"));
        answer(dir.filePath("shot.exr"));  // an extension typed stays
        QCOMPARE(window.askSavePath("Export", dir.path(), {"PNG (*.png)", "OpenEXR (*.exr)"}),
                 dir.filePath("shot.exr"));
    }

    void everyFileAndEditActionHasAKey() {
        // Qt's standard Save As and Preferences keys are empty on some platforms.
        MainWindow window;
        int checked = 0;
        for (QAction* a : window.findChildren<QAction*>()) {
            const QString t = a->text();
            if (t.startsWith("&New") || t.startsWith("&Open…") || t == "&Save" ||
                t.startsWith("Save &As") || t.startsWith("&Export") || t.startsWith("&Render") ||
                t == "&Quit" || t.startsWith("&Preferences")) {
                QVERIFY2(!a->shortcut().isEmpty(), qPrintable(t));
                ++checked;
            }
        }
        QCOMPARE(checked, 8);
    }

    void aNumberTypedAndNotEnteredIsSavedAndAskedAbout() {
        // The radius typed into its field, the focus still there: Save writes it, and
        // closing asks about it rather than dropping it.
        QTemporaryDir dir;
        const QString copy = dir.filePath("sphere.json");
        QVERIFY(QFile::copy(kScenes + "sphere.json", copy));
        MainWindow window;
        QVERIFY(openActive(window, copy));
        window.selectObject("ball");
        auto* properties = window.findChild<PropertiesDock*>();
        raiseDockOf(properties);
        QTest::qWait(50);
        QDoubleSpinBox* radius = nullptr;
        for (auto* field : properties->findChildren<QDoubleSpinBox*>())
            if (field->isVisible() && !qobject_cast<Vec3Edit*>(field->parentWidget()) &&
                field->value() == 1.0)
                radius = field;
        QVERIFY(radius);
        radius->setFocus();
        radius->selectAll();
        QTest::keyClicks(radius, "0.75");
        QVERIFY(!window.document()->isModified());  // not entered yet
        QVERIFY(window.saveFile(copy));
        QVERIFY(readAll(copy).contains("\"radius\": 0.75"));
        QVERIFY(!window.document()->isModified());
        QCOMPARE(window.focusWidget(), radius);
        radius->selectAll();
        QTest::keyClicks(radius, "0.5");
        bool asked = false;
        QString question;
        answerNextQuestion(QMessageBox::Cancel, &asked, &question);
        QVERIFY(!window.close());
        QVERIFY(asked);
        QCOMPARE(question, QString("sphere.json has unsaved changes. Save them first?"));
        QVERIFY(window.document()->json()["objects"][0]["radius"] == 0.5);
    }

    void aNameTypedInPlaceAndNotEnteredIsSavedAndAskedAbout() {
        // A rename typed into a list's or the scene tree's in-place editor (F2), Enter not
        // pressed: Save writes it, and closing asks about it rather than dropping it.
        QTemporaryDir dir;
        const QString copy = dir.filePath("sphere.json");
        QVERIFY(QFile::copy(kScenes + "sphere.json", copy));
        MainWindow window;
        QVERIFY(openActive(window, copy));
        auto typeInPlace = [&](QAbstractItemView* view, const QModelIndex& at,
                               const QString& text) {
            raiseDockOf(view);
            QTest::qWait(50);
            view->setCurrentIndex(at);
            view->edit(at);
            auto* editor = qobject_cast<QLineEdit*>(QApplication::focusWidget());
            QVERIFY(editor);
            QCOMPARE(editor->parentWidget(), view->viewport());
            editor->selectAll();
            QTest::keyClicks(editor, text);
        };
        auto* materials = window.materialsDock()->findChild<QListWidget*>();
        QVERIFY(materials && materials->count() == 1);
        typeInPlace(materials, materials->model()->index(0, 0), "typed_name");
        QVERIFY(!window.document()->isModified());  // not entered yet
        QVERIFY(window.saveFile(copy));
        QVERIFY(readAll(copy).contains("\"typed_name\""));
        QVERIFY(!window.document()->isModified());
        QCOMPARE(materials->item(0)->text(), QString("typed_name"));

        QTreeView* tree = window.sceneDock()->view();
        typeInPlace(tree, tree->model()->index(0, 0), "orb");
        QVERIFY(!window.document()->isModified());
        bool asked = false;
        answerNextQuestion(QMessageBox::Cancel, &asked);
        QVERIFY(!window.close());
        QVERIFY(asked);
        QVERIFY(window.document()->json()["objects"][0]["name"] == "orb");
    }
};

QTEST_MAIN(StudioFilesTest)
#include "studio_files_test.moc"
