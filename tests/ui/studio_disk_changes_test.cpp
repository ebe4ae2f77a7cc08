// SPDX-License-Identifier: MIT
//
// The open scene's file changed by another program: the studio asks whether to reload it
// (Keep is the default with unsaved changes, and keeping makes the scene unsaved), says
// when it has gone, and never asks about its own saves, even when another program replaced
// the file by a rename before.
#include <QApplication>
#include <QFile>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <variant>

#include "studio/log_dock.h"
#include "studio/main_window.h"

using namespace irt;
using namespace irt::studio;

namespace {

const QString kSphere = QStringLiteral(IRT_SOURCE_DIR "/scenes/sphere.json");

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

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

QMessageBox* questionOf(MainWindow& window) {
    auto* box = window.findChild<QMessageBox*>(QStringLiteral("sceneChangedBox"));
    return box && box->isVisible() ? box : nullptr;
}

void click(QMessageBox* box, const char* name) {
    auto* button = box->findChild<QPushButton*>(QString::fromLatin1(name));
    QVERIFY(button);
    button->click();
}

}  // namespace

class StudioDiskChangesTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void aChangeOnDiskAsksAndReloads() {
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QCOMPARE(radius(window), 1.0);

        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QTRY_VERIFY_WITH_TIMEOUT(questionOf(window), 10000);
        QMessageBox* box = questionOf(window);
        // Nothing unsaved here: reloading loses nothing, so it is the default.
        QCOMPARE(box->defaultButton()->objectName(), QStringLiteral("reload"));
        click(box, "reload");
        QCOMPARE(radius(window), 0.5);
        QVERIFY(!window.document()->isModified());
        QCOMPARE(window.document()->filePath(), path);

        // The watch goes on after a reload, and through a file replaced by a rename.
        QVERIFY(writeByRename(path, sphereWithRadius("0.25")));
        QTRY_VERIFY_WITH_TIMEOUT(questionOf(window), 10000);
        click(questionOf(window), "reload");
        QCOMPARE(radius(window), 0.25);
        QVERIFY(writeInPlace(path, sphereWithRadius("0.75")));
        QTRY_VERIFY_WITH_TIMEOUT(questionOf(window), 10000);
        click(questionOf(window), "reload");
        QCOMPARE(radius(window), 0.75);
    }

    void keepingThisVersionLeavesItUnsavedAndSaveWritesIt() {
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        CameraDesc camera = window.document()->description().camera;
        camera.fovYDeg = 25.0;
        QVERIFY(window.setCamera(camera));

        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QTRY_VERIFY_WITH_TIMEOUT(questionOf(window), 10000);
        QMessageBox* box = questionOf(window);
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
        QVERIFY(!questionOf(window));
    }

    void anUnchangedSceneKeptBecomesUnsaved() {
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QVERIFY(writeByRename(path, sphereWithRadius("0.5")));
        QTRY_VERIFY_WITH_TIMEOUT(questionOf(window), 10000);
        click(questionOf(window), "keep");
        QCOMPARE(radius(window), 1.0);
        // Else closing would not ask, and this version would be gone.
        QVERIFY(window.document()->isModified());
        QVERIFY(window.windowTitle().startsWith("scene.json*"));
    }

    void aFileThatNoLongerLoadsKeepsTheScene() {
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QVERIFY(writeInPlace(path, sphereWithRadius("-1")));
        QTRY_VERIFY_WITH_TIMEOUT(questionOf(window), 10000);
        click(questionOf(window), "reload");
        auto* error = window.findChild<QMessageBox*>(QStringLiteral("errorBox"));
        QVERIFY(error);
        QVERIFY(error->text().contains("scene.json:"));
        QCOMPARE(radius(window), 1.0);
        QVERIFY(window.document()->isModified());  // the file holds something else now
        error->close();
    }

    void ownSavesAndTheSameBytesAskNothing() {
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        CameraDesc camera = window.document()->description().camera;
        camera.fovYDeg = 25.0;
        QVERIFY(window.setCamera(camera));
        QVERIFY(window.saveFile(path));
        // Written again with what it holds (a tool that touches or rewrites the file).
        QVERIFY(writeByRename(path, readAll(path)));
        // Another file of the folder.
        QVERIFY(writeInPlace(dir.filePath("other.json"), "{}"));
        QTest::qWait(1500);
        QVERIFY(!questionOf(window));
        QVERIFY(!window.document()->isModified());
    }

    void aFileThatGoesIsSaidAndOneThatComesBackIsAskedAbout() {
        QTemporaryDir dir;
        const QString path = dir.filePath("scene.json");
        QVERIFY(QFile::copy(kSphere, path));
        MainWindow window;
        QVERIFY(window.openFile(path, false));
        QVERIFY(QFile::remove(path));
        QTRY_VERIFY_WITH_TIMEOUT(
            window.logDock()->toPlainText().contains("was removed or renamed on disk"), 10000);
        QVERIFY(!questionOf(window));
        // Back with the same bytes: nothing to ask. Back with others: the question.
        QVERIFY(QFile::copy(kSphere, path));
        QTest::qWait(1500);
        QVERIFY(!questionOf(window));
        QVERIFY(writeInPlace(path, sphereWithRadius("0.5")));
        QTRY_VERIFY_WITH_TIMEOUT(questionOf(window), 10000);
        click(questionOf(window), "reload");
        QCOMPARE(radius(window), 0.5);
    }
};

QTEST_MAIN(StudioDiskChangesTest)
#include "studio_disk_changes_test.moc"
