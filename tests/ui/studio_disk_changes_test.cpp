// SPDX-License-Identifier: MIT
//
// The open scene's file changed by another program: the studio asks whether to reload it
// (Keep is the default with unsaved changes, typing not entered yet included, and keeping
// makes the scene unsaved), says when it has gone (the scene is unsaved then), watches a
// folder made again or swapped for another by renames (through a link to it too), asks
// about a linked file (through a chain of links) whose target comes back, is not held off
// by a busy parent folder, sees a rewrite that put the time back, closes the question when a
// save answers it, and never asks about its own saves, even when another program replaced
// the file by a rename before.
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <memory>
#include <variant>

#include "studio/log_dock.h"
#include "studio/main_window.h"
#include "studio/path_watch.h"
#include "studio/settings_dock.h"
#include "studio_files_util.h"

using namespace irt;
using namespace irt::studio;

namespace {

const QString kSphere = QStringLiteral(IRT_SOURCE_DIR "/scenes/sphere.json");

using testing::answerNextQuestion;
using testing::askedAboutTheFile;
using testing::readAll;
using testing::sceneChangedQuestion;

/// Writes `bytes` in place, as an editor that truncates and writes does.
bool writeInPlace(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    return f.open(QIODevice::WriteOnly | QIODevice::Truncate) && f.write(bytes) == bytes.size();
}

/// Writes `bytes` to a new file renamed over `path`, as an editor that saves atomically does.
bool writeByRename(const QString& path, const QByteArray& bytes) {
    QSaveFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size() && f.commit();
}

/// sphere.json with the ball's radius changed to `radius`.
QByteArray sphereWithRadius(const QString& radius) {
    QByteArray bytes = readAll(kSphere);
    bytes.replace("\"radius\": 1.0", ("\"radius\": " + radius).toUtf8());
    return bytes;
}

double radius(MainWindow& window) {
    return std::get<SphereDesc>(window.document()->description().objects.at(0).shape).radius;
}

/// A copy of sphere.json in a folder of its own, open in a studio window.
struct OpenCopy {
    QTemporaryDir dir;
    QString path = dir.filePath("scene.json");
    MainWindow window;
    bool opened = QFile::copy(kSphere, path) && window.openFile(path, false);
};

void click(QMessageBox* box, const char* name) {
    auto* button = box->findChild<QPushButton*>(QString::fromLatin1(name));
    QVERIFY(button);
    button->click();
}

/// Waits for the question and answers Reload; false when none came.
bool reloadWhenAsked(MainWindow& window) {
    if (!askedAboutTheFile(window))
        return false;
    click(sceneChangedQuestion(window), "reload");
    return true;
}

}  // namespace

class StudioDiskChangesTest : public QObject {
    Q_OBJECT
    std::unique_ptr<OpenCopy> copy_;  ///< each test's scene, open in a window (init)

private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }
    void init() {
        copy_ = std::make_unique<OpenCopy>();
        QVERIFY(copy_->opened);
    }
    void cleanup() { copy_.reset(); }

    void aChangeOnDiskAsksAndReloads() {
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        QCOMPARE(radius(window), 1.0);

        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(askedAboutTheFile(window));
        QMessageBox* box = sceneChangedQuestion(window);
        // Nothing unsaved here: reloading loses nothing, so it is the default.
        QCOMPARE(box->defaultButton()->objectName(), QStringLiteral("reload"));
        click(box, "reload");
        QCOMPARE(radius(window), 0.5);
        QVERIFY(!window.document()->isModified());
        QCOMPARE(window.document()->filePath(), path);

        // The watch goes on after a reload, and through a file replaced by a rename.
        QVERIFY(writeByRename(path, sphereWithRadius("0.25")));
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 0.25);
        QVERIFY(writeInPlace(path, sphereWithRadius("0.75")));
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 0.75);
    }

    void keepingThisVersionLeavesItUnsavedAndSaveWritesIt() {
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        CameraDesc camera = window.document()->description().camera;
        camera.fovYDeg = 25.0;
        QVERIFY(window.setCamera(camera));

        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(askedAboutTheFile(window));
        QMessageBox* box = sceneChangedQuestion(window);
        // Unsaved work here: the default keeps it.
        QCOMPARE(box->defaultButton()->objectName(), QStringLiteral("keep"));
        QVERIFY(box->text().contains("lose the changes"));
        click(box, "keep");
        QCOMPARE(radius(window), 1.0);
        QCOMPARE(window.document()->description().camera.fovYDeg, 25.0);
        // Undone to the state it was opened in, the scene is still not what the file holds.
        window.document()->undoStack()->undo();
        QVERIFY(window.document()->isModified());

        // Saving writes this version and asks nothing about its own write.
        QVERIFY(window.saveFile(path));
        QVERIFY(!window.document()->isModified());
        QVERIFY(readAll(path).contains("\"radius\": 1"));
        QTest::qWait(1000);
        QVERIFY(!sceneChangedQuestion(window));
    }

    void anUnchangedSceneKeptBecomesUnsaved() {
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        QVERIFY(writeByRename(path, sphereWithRadius("0.5")));
        QVERIFY(askedAboutTheFile(window));
        click(sceneChangedQuestion(window), "keep");
        QCOMPARE(radius(window), 1.0);
        // Else closing would not ask, and this version would be gone.
        QVERIFY(window.document()->isModified());
        QVERIFY(window.windowTitle().startsWith("scene.json*"));
    }

    void aFileThatNoLongerLoadsKeepsTheScene() {
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        QVERIFY(writeInPlace(path, sphereWithRadius("-1")));
        QVERIFY(reloadWhenAsked(window));
        auto* error = window.findChild<QMessageBox*>(QStringLiteral("errorBox"));
        QVERIFY(error);
        QVERIFY(error->text().contains("scene.json:"));
        QCOMPARE(radius(window), 1.0);
        QVERIFY(window.document()->isModified());  // the file holds something else now
        error->close();
    }

    void ownSavesAndTheSameBytesAskNothing() {
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        CameraDesc camera = window.document()->description().camera;
        camera.fovYDeg = 25.0;
        QVERIFY(window.setCamera(camera));
        QVERIFY(window.saveFile(path));
        // Written again with what it holds (a tool that touches or rewrites the file).
        QVERIFY(writeByRename(path, readAll(path)));
        // Another file of the folder.
        QVERIFY(writeInPlace(copy_->dir.filePath("other.json"), "{}"));
        QTest::qWait(1500);
        QVERIFY(!sceneChangedQuestion(window));
        QVERIFY(!window.document()->isModified());
    }

    void aFileThatGoesIsSaidAndOneThatComesBackIsAskedAbout() {
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        QVERIFY(QFile::remove(path));
        QTRY_VERIFY_WITH_TIMEOUT(
            window.logDock()->toPlainText().contains("was removed or renamed on disk"), 10000);
        QVERIFY(!sceneChangedQuestion(window));
        // The studio holds the only copy now: closing would ask.
        QVERIFY(window.document()->isModified());
        // Back with the same bytes: nothing to ask. Back with others: the question.
        QVERIFY(QFile::copy(kSphere, path));
        QTest::qWait(1500);
        QVERIFY(!sceneChangedQuestion(window));
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 0.5);
    }

    void aFolderRemovedAndMadeAgainIsWatchedAgain() {
        // A branch switch, or a folder restored from a backup: both watches go with the old
        // folder, and a later change must still ask.
        QTemporaryDir root;
        const QString folder = root.filePath("scenes");
        const QString path = folder + "/scene.json";
        QVERIFY(QDir().mkpath(folder));
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QVERIFY(QDir(folder).removeRecursively());
        QTRY_VERIFY_WITH_TIMEOUT(
            window.logDock()->toPlainText().contains("was removed or renamed on disk"), 10000);
        QTest::qWait(300);
        QVERIFY(QDir().mkpath(folder));
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 0.5);
        QVERIFY(writeInPlace(path, sphereWithRadius("0.25")));
        QVERIFY(askedAboutTheFile(window));
    }

    void aFolderSwappedByRenamesIsWatchedFromThenOn() {
        // A checkout or a sync tool that replaces the scene's folder by renames: the
        // watches on the old folder and its file go with it, and a later change must ask.
        QTemporaryDir root;
        QDir top(root.path());
        const QString path = root.filePath("scenes/scene.json");
        QVERIFY(top.mkpath("scenes") && top.mkpath("new"));
        QVERIFY(QFile::copy(kSphere, path));
        QVERIFY(QFile::copy(kSphere, root.filePath("new/scene.json")));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QVERIFY(top.rename("scenes", "old") && top.rename("new", "scenes"));
        QTest::qWait(1000);  // the same bytes: nothing to ask
        QVERIFY(!sceneChangedQuestion(window));
        QVERIFY(!window.document()->isModified());
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 0.5);
    }

    void aLinkedFolderSwappedAtItsTargetIsWatchedFromThenOn() {
        // The scene opened through a link to its folder; the folder the link leads to is
        // swapped for another by renames.
        QTemporaryDir root;
        QDir top(root.path());
        QVERIFY(top.mkpath("data/proj") && top.mkpath("data/new") && top.mkpath("home"));
        QVERIFY(QFile::copy(kSphere, root.filePath("data/proj/scene.json")));
        QVERIFY(QFile::copy(kSphere, root.filePath("data/new/scene.json")));
        QVERIFY(QFile::link(root.filePath("data/proj"), root.filePath("home/proj")));
        const QString path = root.filePath("home/proj/scene.json");
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QVERIFY(top.rename("data/proj", "data/old") && top.rename("data/new", "data/proj"));
        QTest::qWait(1000);
        QVERIFY(!sceneChangedQuestion(window));
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 0.5);
    }

    void aLinkedFileWhoseTargetComesBackIsAskedAbout() {
        // Through a chain of two links, each in a folder of its own.
        QTemporaryDir root;
        QDir top(root.path());
        QVERIFY(top.mkpath("data") && top.mkpath("home") && top.mkpath("mid"));
        const QString target = root.filePath("data/real.json");
        QVERIFY(QFile::copy(kSphere, target));
        QVERIFY(QFile::link(target, root.filePath("mid/scene.json")));
        const QString path = root.filePath("home/scene.json");
        QVERIFY(QFile::link(root.filePath("mid/scene.json"), path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QVERIFY(QFile::remove(target));
        QTRY_VERIFY_WITH_TIMEOUT(
            window.logDock()->toPlainText().contains("was removed or renamed on disk"), 10000);
        QVERIFY(writeInPlace(target, sphereWithRadius("0.5")));
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 0.5);
    }

    void aBusyParentFolderDoesNotHoldTheQuestionOff() {
        // A sync tool writing temporary files beside the scene's folder, every 100 ms.
        QTemporaryDir root;
        QDir top(root.path());
        QVERIFY(top.mkpath("proj"));
        const QString path = root.filePath("proj/scene.json");
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QTimer noise;
        int n = 0;
        QObject::connect(&noise, &QTimer::timeout, [&] {
            writeInPlace(root.filePath(".state.tmp"), QByteArray::number(++n));
            QFile::remove(root.filePath("state"));
            QFile::rename(root.filePath(".state.tmp"), root.filePath("state"));
        });
        noise.start(100);
        QTest::qWait(300);
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QElapsedTimer clock;
        clock.start();
        // A look at most 1 s after the first notice, the one that agrees 250 ms after it
        // (3 s allows for a loaded machine; the noise goes on until the question comes).
        while (!sceneChangedQuestion(window) && clock.elapsed() < 3000) QTest::qWait(20);
        QVERIFY2(sceneChangedQuestion(window),
                 "no question within 3 s while the parent folder is busy");
        QVERIFY(noise.isActive());
        noise.stop();
        click(sceneChangedQuestion(window), "reload");
        QCOMPARE(radius(window), 0.5);
    }

    void aRewriteThatPutsTheTimeBackIsSeen() {
        // cp -p, rsync -t, an unpacked archive: the same size and modification time.
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        const QDateTime modified = QFileInfo(path).lastModified();
        QVERIFY(writeInPlace(path, sphereWithRadius("2.0")));  // as many bytes as 1.0
        QCOMPARE(QFileInfo(path).size(), QFileInfo(kSphere).size());
        {
            QFile f(path);
            QVERIFY(f.open(QIODevice::ReadWrite));
            QVERIFY(f.setFileTime(modified, QFileDevice::FileModificationTime));
        }
        QVERIFY(reloadWhenAsked(window));
        QCOMPARE(radius(window), 2.0);
    }

    void aNumberTypedAndNotEnteredCountsAsUnsavedWhenAsked() {
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        window.show();
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        SettingsDock* settings = window.settingsDock();
        for (QWidget* w = settings; w; w = w->parentWidget())
            if (auto* dock = qobject_cast<QDockWidget*>(w))
                dock->raise();  // its tab in front
        QTest::qWait(50);
        QSpinBox* depth = settings->maxDepth();
        depth->setFocus();
        depth->selectAll();
        QTest::keyClicks(depth, "9");
        QVERIFY(!window.document()->isModified());  // not entered yet
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(askedAboutTheFile(window));
        // The typed depth is an edit now, which Reload would lose: the question says so,
        // and keeps it by default.
        QCOMPARE(window.document()->description().settings.maxDepth, 9);
        QMessageBox* box = sceneChangedQuestion(window);
        QCOMPARE(box->defaultButton()->objectName(), QStringLiteral("keep"));
        QVERIFY(box->text().contains("lose the changes"));
        click(box, "keep");
    }

    void aSaveWhileTheQuestionIsOpenAnswersIt() {
        // Save from a dialog that was open already (the unsaved-changes question): the file
        // holds this scene now, and the question no longer applies.
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QVERIFY(askedAboutTheFile(window));
        QVERIFY(window.saveFile(path));
        QTRY_VERIFY(!sceneChangedQuestion(window));
        QTest::qWait(1000);
        QVERIFY(!sceneChangedQuestion(window));
        QVERIFY(!window.document()->isModified());
        QVERIFY(readAll(path).contains("\"radius\": 1"));
    }

    void aSaveBeforeTheWatchHasAskedAsksFirst() {
        // Another program's write is asked about once two looks agree (some 500 ms); a
        // Ctrl+S in that time asks before it replaces the write. (The watch is held off
        // here, so that its own question cannot come first on a slow machine.)
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        for (PathWatch* watch : window.findChildren<PathWatch*>()) watch->blockSignals(true);
        CameraDesc camera = window.document()->description().camera;
        camera.fovYDeg = 25.0;
        QVERIFY(window.setCamera(camera));
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        bool askedNow = false;
        QString text;
        answerNextQuestion(QMessageBox::Cancel, &askedNow, &text);
        QVERIFY(!window.saveFile(path));
        QVERIFY(askedNow);
        QVERIFY(text.contains("Another program changed scene.json"));
        QVERIFY(readAll(path).contains("\"radius\": 0.5"));
        QVERIFY(window.document()->isModified());
        // Told not to, the scene counts as unsaved, as after Keep This Version; the user
        // knows of the change now, so the next Save replaces it without asking again.
        QVERIFY(window.document()->isModified());
        askedNow = false;
        answerNextQuestion(QMessageBox::Cancel, &askedNow);
        QVERIFY(window.saveFile(path));
        QTest::qWait(300);  // the answer's timer has run: no question came for it
        QVERIFY(!askedNow);
        QVERIFY(readAll(path).contains("\"radius\": 1"));
        QVERIFY(!window.document()->isModified());

        // Asked again after another write, Save replaces it.
        QVERIFY(writeInPlace(path, sphereWithRadius("0.25")));
        answerNextQuestion(QMessageBox::Save, &askedNow);
        QVERIFY(window.saveFile(path));
        QVERIFY(askedNow);
        QVERIFY(readAll(path).contains("\"radius\": 1"));
    }

    void theWatchDoesNotAskAgainWhileTheSaveAsks() {
        // The question before a save stays open past the watch's looks: the watch sees the
        // change then, and must not stack its own question on it.
        const QString& path = copy_->path;
        MainWindow& window = copy_->window;
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        int boxes = -1;
        QTimer::singleShot(1500, [&] {
            boxes = 0;
            for (QWidget* w : QApplication::topLevelWidgets())
                if (qobject_cast<QMessageBox*>(w) && w->isVisible())
                    ++boxes;
            auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
            if (box)
                box->button(QMessageBox::Cancel)->click();
        });
        QVERIFY(!window.saveFile(path));
        QCOMPARE(boxes, 1);
        QTest::qWait(1000);
        QVERIFY(!sceneChangedQuestion(window));
        // Not replaced, not reloaded: this version counts as unsaved, as after Keep.
        QVERIFY(readAll(path).contains("\"radius\": 0.5"));
        QVERIFY(window.document()->isModified());
        QCOMPARE(radius(window), 1.0);
    }
};

QTEST_MAIN(StudioDiskChangesTest)
#include "studio_disk_changes_test.moc"
