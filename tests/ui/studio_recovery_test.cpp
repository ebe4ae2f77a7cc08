// SPDX-License-Identifier: MIT
//
// No lost work: autosave writes the recovery file, keeps a note's typed text, and removes
// its file once nothing is unsaved; two studios keep their own files; a start with a file
// named keeps restored work; a recovery that does not load stays for the next start; a
// session's end (SIGTERM) keeps unsaved work, even while the recovery question is open.
#include <csignal>

#include <QApplication>
#include <QDateTime>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QLockFile>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoStack>

#include "edit/scene_document.h"
#include "studio/annotations_dock.h"
#include "studio/main_window.h"
#include "studio/termination.h"
#include "studio_files_util.h"

using namespace irt;
using namespace irt::studio;

namespace {
const QString& kScenes = testing::kSceneDir;
using testing::answerNextQuestion;
using testing::askedAboutTheFile;
using testing::readAll;
using testing::sceneChangedQuestion;
using testing::writeAll;

/// Shows `window` and answers Yes to its question about work left by a crash (the tests
/// otherwise keep it from asking); what offerRecovery returned.
bool recoverAnsweringYes(MainWindow& window) {
    qunsetenv("IRT_STUDIO_NO_AUTOSAVE_PROMPT");
    window.show();
    answerNextQuestion(QMessageBox::Yes);
    const bool restored = window.offerRecovery();
    qputenv("IRT_STUDIO_NO_AUTOSAVE_PROMPT", "1");
    return restored;
}
}  // namespace

class StudioRecoveryTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void autosaveWritesRecovery() {
        MainWindow window;
        QFile::remove(MainWindow::recoveryPath());
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        window.autosave();
        QVERIFY(!QFile::exists(MainWindow::recoveryPath()));  // nothing unsaved yet
        CameraDesc c = window.document()->description().camera;
        c.fovYDeg = 20.0;
        QVERIFY(window.setCamera(c));
        window.autosave();
        QByteArray text = readAll(MainWindow::recoveryPath());
        QVERIFY(text.startsWith((window.document()->filePath() + "\n").toUtf8()));
        QVERIFY(text.contains("\"fov_y_deg\": 20"));
        QFile::remove(MainWindow::recoveryPath());
    }

    void autosaveRemovesTheRecoveryFileOnceNothingIsUnsaved() {
        // Undone to the saved state (or discarded by New or Open): a file left from before
        // would offer work the user threw away after a crash.
        MainWindow window;
        QFile::remove(MainWindow::recoveryPath());
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        CameraDesc c = window.document()->description().camera;
        c.fovYDeg = 20.0;
        QVERIFY(window.setCamera(c));
        window.autosave();
        QVERIFY(QFile::exists(MainWindow::recoveryPath()));
        window.document()->undoStack()->undo();
        QVERIFY(!window.document()->isModified());
        window.autosave();
        QVERIFY(!QFile::exists(MainWindow::recoveryPath()));
        // The same after File > New.
        QVERIFY(window.setCamera(c));
        window.autosave();
        QVERIFY(QFile::exists(MainWindow::recoveryPath()));
        window.document()->newScene();
        window.autosave();
        QVERIFY(!QFile::exists(MainWindow::recoveryPath()));
        // Discarded work goes at once, not at the next tick: a crash before it (or autosave
        // turned off) offered it back (the UX review).
        QVERIFY(window.setCamera(c));
        window.autosave();
        QVERIFY(QFile::exists(MainWindow::recoveryPath()));
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        QVERIFY(!QFile::exists(MainWindow::recoveryPath()));
    }

    void autosaveKeepsANotesTypedTextWithoutMakingItAnEdit() {
        MainWindow window;
        QFile::remove(MainWindow::recoveryPath());
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        AnnotationsDock* notes = window.annotationsDock();
        QVERIFY(notes->addNote("first", QString(), Vec3(0.0)));
        window.autosave();
        QVERIFY(!readAll(MainWindow::recoveryPath()).contains("typed, not applied"));
        const int steps = window.document()->undoStack()->count();
        auto* text = notes->findChild<QPlainTextEdit*>();
        QVERIFY(text);
        text->selectAll();
        QTest::keyClicks(text, "typed, not applied");
        QVERIFY(notes->hasUncommittedText());
        window.autosave();
        QVERIFY(readAll(MainWindow::recoveryPath()).contains("\"typed, not applied\""));
        QCOMPARE(window.document()->undoStack()->count(), steps);
        QVERIFY(notes->hasUncommittedText());
        // Typed into a scene that has nothing else unsaved: the file is written all the same.
        QTemporaryDir dir;
        QVERIFY(window.saveFile(dir.filePath("saved.json")));  // commits the text first
        QVERIFY(!window.document()->isModified());
        QVERIFY(!QFile::exists(MainWindow::recoveryPath()));
        text->moveCursor(QTextCursor::End);
        QTest::keyClicks(text, " and more");
        QVERIFY(notes->hasUncommittedText());
        window.autosave();
        QVERIFY(readAll(MainWindow::recoveryPath()).contains("\"typed, not applied and more\""));
        QVERIFY(!window.document()->isModified());
        QFile::remove(MainWindow::recoveryPath());
    }

    void aSceneNamedAtStartDoesNotDropRestoredWork() {
        // irt-studio FILE after a crash, restore answered Yes: the restored work of FILE
        // itself stays; another file replaces it only once the user said so.
        MainWindow window;
        const QString sphere = kScenes + "sphere.json";
        SceneDocument restored = SceneDocument::load(sphere.toStdString());
        restored.apply(
            Json::array({{{"op", "replace"}, {"path", "/camera/fov_y_deg"}, {"value", 33.0}}}));
        window.document()->restore(std::move(restored), sphere);
        QVERIFY(window.openOnStart(sphere, true));
        QVERIFY(window.document()->isModified());
        QCOMPARE(window.document()->description().camera.fovYDeg, 33.0);
        bool asked = false;
        answerNextQuestion(QMessageBox::Cancel, &asked);
        QVERIFY(!window.openOnStart(kScenes + "csg.json", true));
        QVERIFY(asked);
        QCOMPARE(window.document()->filePath(), sphere);
        QCOMPARE(window.document()->description().camera.fovYDeg, 33.0);
        QVERIFY(window.document()->isModified());
        // With nothing restored the file simply opens.
        MainWindow fresh;
        QVERIFY(fresh.openOnStart(kScenes + "csg.json", false));
        QCOMPARE(fresh.document()->filePath(), kScenes + "csg.json");
    }

    void twoStudiosKeepTheirOwnRecoveryFiles() {
        // Another studio, still running, holds the lock named after its pid: its file is
        // not left over, and closing this window leaves it alone. A file without a live
        // lock is left by a crash.
        QFile::remove(MainWindow::recoveryPath());
        const qint64 running = QCoreApplication::applicationPid() + 100000;
        const qint64 crashed = QCoreApplication::applicationPid() + 200000;
        const QString theirs =
            MainWindow::recoveryDir() + QString("/recovery-%1.json").arg(running);
        const QString left = MainWindow::recoveryDir() + QString("/recovery-%1.json").arg(crashed);
        QLockFile theirLock(MainWindow::recoveryLockPath(running));
        QVERIFY(theirLock.tryLock(0));
        for (const QString& path : {theirs, left}) {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("\n{}\n");
        }
        QCOMPARE(MainWindow::leftRecoveryFile(), left);
        QVERIFY(QFile::remove(left));
        QCOMPARE(MainWindow::leftRecoveryFile(), QString());
        {
            MainWindow window;
            QVERIFY(window.openFile(kScenes + "sphere.json", false));
            CameraDesc c = window.document()->description().camera;
            c.fovYDeg = 22.0;
            QVERIFY(window.setCamera(c));
            window.autosave();
            QVERIFY(QFile::exists(MainWindow::recoveryPath()));
            window.document()->undoStack()->undo();
            window.show();
            QVERIFY(window.close());  // nothing unsaved: its own file goes, not theirs
        }
        QVERIFY(!QFile::exists(MainWindow::recoveryPath()));
        QVERIFY(QFile::exists(theirs));
        // Once that studio is gone its file is left over.
        theirLock.unlock();
        QCOMPARE(MainWindow::leftRecoveryFile(), theirs);
        QFile::remove(theirs);
    }

    void anUntitledScenesTexturesRecoverInAStudioStartedElsewhere() {
        // An untitled scene's texture paths are relative to the folder the studio ran in.
        // The recovery file names that folder: a studio started in another one looked for
        // the texture in its own, could not read it and restored nothing.
        QTemporaryDir ranIn, startedIn, savedIn;
        QVERIFY(QFile::copy(kScenes + "textures/wood.png", ranIn.filePath("wood.png")));
        const QString ranInPath = QDir(ranIn.path()).canonicalPath();  // as currentPath() is
        // The current folder goes back however the test ends: later tests read kScenes.
        struct BackHome {
            QString home = QDir::currentPath();
            ~BackHome() { QDir::setCurrent(home); }
        } backHome;
        QFile::remove(MainWindow::recoveryPath());
        {
            QVERIFY(QDir::setCurrent(ranIn.path()));
            MainWindow window;
            const Json addTexture = Json::array(
                {{{"op", "add"}, {"path", "/textures/wood"}, {"value", {{"file", "wood.png"}}}}});
            QVERIFY(window.document()->applyEdit(addTexture, "Add texture"));
            window.autosave();
            QVERIFY(readAll(MainWindow::recoveryPath()).startsWith((ranInPath + "/\n").toUtf8()));
        }
        QVERIFY(QDir::setCurrent(startedIn.path()));
        MainWindow window;
        const bool restored = recoverAnsweringYes(window);
        QVERIFY(QDir::setCurrent(backHome.home));
        QVERIFY2(restored, qPrintable(window.findChild<QMessageBox*>("errorBox")
                                          ? window.findChild<QMessageBox*>("errorBox")->text()
                                          : QString("no error shown")));
        QVERIFY(window.document()->filePath().isEmpty());  // untitled still
        QVERIFY(window.document()->isModified());
        QCOMPARE(window.document()->textureFolder(), ranInPath);
        // Saved into a third folder, the texture goes along from where it lies.
        QString error;
        QVERIFY2(window.document()->saveAs(savedIn.filePath("scene.json"), &error),
                 qPrintable(error));
        QVERIFY(QFile::exists(savedIn.filePath("wood.png")));
        QFile::remove(MainWindow::recoveryPath());
    }

    void aRestoreAsksAboutAChangeOnDiskSinceTheCrash() {
        // Edited, then a crash; another program rewrites the file before the next start.
        // Restored, the work must not replace that version at the next Save unasked (the
        // studio review): the studio asks, as about any change another program makes.
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kScenes + "sphere.json", path));
        QFile::remove(MainWindow::recoveryPath());
        {
            MainWindow window;
            QVERIFY(window.openFile(path, false));
            CameraDesc c = window.document()->description().camera;
            c.fovYDeg = 22.0;
            QVERIFY(window.setCamera(c));
            window.autosave();
            QVERIFY(readAll(MainWindow::recoveryPath()).split('\n').value(1).startsWith("sha1:"));
        }
        QByteArray theirs = readAll(path);
        theirs.replace("\"width\": 320", "\"width\": 322");
        QVERIFY(writeAll(path, theirs));
        MainWindow window;
        QVERIFY(recoverAnsweringYes(window));
        QCOMPARE(window.document()->description().camera.fovYDeg, 22.0);
        QVERIFY(askedAboutTheFile(window));
        QMessageBox* question = sceneChangedQuestion(window);
        QVERIFY(question->text().contains("lose the changes made here"));
        question->findChild<QPushButton*>(QStringLiteral("keep"))->click();
        QTRY_VERIFY(!sceneChangedQuestion(window));
        QVERIFY(window.document()->isModified());
        QFile::remove(MainWindow::recoveryPath());

        // The file as the session left it: nothing to ask.
        QVERIFY(window.openFile(path, false));
        CameraDesc c = window.document()->description().camera;
        c.fovYDeg = 23.0;
        QVERIFY(window.setCamera(c));
        window.autosave();
        MainWindow again;
        QVERIFY(recoverAnsweringYes(again));
        QTest::qWait(1500);
        QVERIFY(!again.findChild<QMessageBox*>(QStringLiteral("sceneChangedBox")));
        QFile::remove(MainWindow::recoveryPath());

        // The other program's write is seen and asked about, and the studio dies before
        // the answer: the watch had taken that version as the file's, and the recovery
        // file named it as the one the work was made on (the review of the fix above).
        {
            MainWindow dying;
            QVERIFY(dying.openFile(path, false));
            c.fovYDeg = 24.0;
            QVERIFY(dying.setCamera(c));
            QByteArray later = readAll(path);
            later.replace("\"width\": 322", "\"width\": 324");
            QVERIFY(writeAll(path, later));
            QVERIFY(askedAboutTheFile(dying));
            dying.autosave();
        }
        MainWindow third;
        QVERIFY(recoverAnsweringYes(third));
        QCOMPARE(third.document()->description().camera.fovYDeg, 24.0);
        QVERIFY(askedAboutTheFile(third));
        QFile::remove(MainWindow::recoveryPath());
    }

    void aRecoveryThatCannotLoadKeepsTheWork() {
        // Answered Yes, but the left work does not load (here it is not JSON at all; a
        // texture moved since would do the same): it must outlive this session's autosaves
        // and its close, for the next start. One named after this process moves aside.
        const qint64 crashed = QCoreApplication::applicationPid() + 300000;
        const QString left = MainWindow::recoveryDir() + QString("/recovery-%1.json").arg(crashed);
        const QString older = MainWindow::recoveryDir() + "/recovery.json";
        QFile::remove(older);
        for (const QString& path : {left, MainWindow::recoveryPath()}) {
            QVERIFY(writeAll(path, "\n{\"objects\": [ not json\n"));
            MainWindow window;
            QVERIFY(!recoverAnsweringYes(window));
            auto* error = window.findChild<QMessageBox*>("errorBox");
            QVERIFY(error);
            const QString kept = path == left ? left : older;
            QVERIFY2(error->text().contains(kept), qPrintable(error->text()));
            window.autosave();  // nothing unsaved: this session's own file goes
            QVERIFY(window.close());
            QVERIFY(!QFile::exists(MainWindow::recoveryPath()));
            QVERIFY(readAll(kept).contains("not json"));
            QCOMPARE(MainWindow::leftRecoveryFile(), kept);  // offered again
            QVERIFY(QFile::remove(kept));
        }
    }

    void workThatCannotLoadBesideAnOlderFileIsOfferedAgainToo() {
        // recovery.json was taken, so the work went to a name no start looked at again,
        // against the guide's "offered again at the next start" (the UX review).
        const QString older = MainWindow::recoveryDir() + "/recovery.json";
        {
            QFile f(older);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("\n{\"older\": [ not json\n");
            f.setFileTime(QDateTime::currentDateTime().addSecs(-60),
                          QFileDevice::FileModificationTime);  // the other is newer
        }
        QVERIFY(writeAll(MainWindow::recoveryPath(), "\n{\"objects\": [ not json\n"));
        {
            MainWindow window;
            QVERIFY(!recoverAnsweringYes(window));
            QVERIFY(window.close());
        }
        const QStringList kept =
            QDir(MainWindow::recoveryDir()).entryList({"recovery-kept-*.json"}, QDir::Files);
        QCOMPARE(kept.size(), 1);
        const QString keptPath = MainWindow::recoveryDir() + "/" + kept.front();
        QVERIFY(readAll(keptPath).contains("objects"));
        QVERIFY(readAll(older).contains("older"));
        // Both are offered at the starts that follow, the newer first.
        QCOMPARE(MainWindow::leftRecoveryFile(), keptPath);
        QVERIFY(QFile::remove(keptPath));
        QCOMPARE(MainWindow::leftRecoveryFile(), older);
        QVERIFY(QFile::remove(older));
    }

    // The termination tests end the event loops with QCoreApplication::exit, as the studio
    // does; endQuit() then clears the quit state that would end every later loop at once.
    void terminationKeepsUnsavedWork() {
        // A logout's SIGTERM: the window writes its recovery file and closes without asking.
        MainWindow window;
        QFile::remove(MainWindow::recoveryPath());
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        CameraDesc c = window.document()->description().camera;
        c.fovYDeg = 21.0;
        QVERIFY(window.setCamera(c));
        window.show();
        {
            const TerminationWatcher watcher(window);
            QVERIFY(::raise(SIGTERM) == 0);
            QTRY_VERIFY(!window.isVisible());
            QCOMPARE(watcher.status(), 128 + SIGTERM);
        }
        endQuit();
        QVERIFY(readAll(MainWindow::recoveryPath()).contains("\"fov_y_deg\": 21"));
        QFile::remove(MainWindow::recoveryPath());
    }

    void terminationWhileAskingAboutRecoveryKeepsTheFile() {
        // The signal comes while the start-up question about a recovery file is open: the
        // question ends unanswered, and the file must stay for the next start.
        MainWindow window;
        {
            QFile f(MainWindow::recoveryPath());
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("\n{}\n");
        }
        qunsetenv("IRT_STUDIO_NO_AUTOSAVE_PROMPT");
        window.show();
        const TerminationWatcher watcher(window);
        QTimer::singleShot(200, [] { ::raise(SIGTERM); });
        QVERIFY(!window.offerRecovery());
        QCOMPARE(watcher.status(), 128 + SIGTERM);
        QVERIFY(window.isTerminating());
        QVERIFY(QFile::exists(MainWindow::recoveryPath()));
        endQuit();
        QFile::remove(MainWindow::recoveryPath());
    }

private:
    static void endQuit() {
        QTimer::singleShot(0, [] { QCoreApplication::exit(0); });
        QCoreApplication::exec();
    }
};

QTEST_MAIN(StudioRecoveryTest)
#include "studio_recovery_test.moc"
