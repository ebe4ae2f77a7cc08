// SPDX-License-Identifier: MIT
//
// A texture's file changed by another program: the viewport builds the scene again on its
// own, and its refined frame is exact to ε against a fresh base render of the new texels
// (interpolants of the old texels would be far off); the scene is not an edit away from its
// file. Files saved in place and by rename both count; a file removed makes the scene
// unrenderable, and put back it renders again without F5. A save of a file the scene does
// not use changes nothing.
#include <QDir>
#include <QFile>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QUndoStack>
#include <filesystem>

#include "image/image.h"
#include "render/texture.h"
#include "studio/document.h"
#include "studio/log_dock.h"
#include "studio/texture_watch.h"
#include "studio_fixture.h"

using namespace irt;
using namespace irt::studio;
using namespace irt::studio::testing;

namespace {

/// A 4 × 4 PNG of one colour, as bytes.
QByteArray pngOf(const QTemporaryDir& dir, glm::vec3 colour) {
    Image image(4, 4);
    for (auto& p : image.pixels()) p = colour;
    const QString path = dir.filePath("encoded.png");
    writeImage(image, path.toStdString());
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

bool writeInPlace(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    return f.open(QIODevice::WriteOnly | QIODevice::Truncate) && f.write(bytes) == bytes.size();
}

/// Waits for a refined interp frame of a scene built after generation `after`.
FramePtr waitForRebuild(Studio& s, std::uint64_t after) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 120000) {
        const FramePtr f = s.viewport->latestFullFrame();
        if (f && f->generation > after && f->refined && f->mode == ui::RenderMode::Interp &&
            s.viewport->upToDate())
            return f;
        QTest::qWait(50);
    }
    return nullptr;
}

}  // namespace

class StudioTextureFilesTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void aTextureSavedByAnotherProgramRendersAgain() {
        QTemporaryDir dir;
        namespace fs = std::filesystem;
        const fs::path root = dir.path().toStdString();
        fs::copy(IRT_SOURCE_DIR "/scenes/textures.json", root / "textures.json");
        fs::copy(IRT_SOURCE_DIR "/scenes/textures", root / "textures");
        const QString wood = dir.filePath("textures/wood.png");
        Studio s(dir.filePath("textures.json"));
        QVERIFY(s.settle());
        StudioDocument* doc = s.window.document();
        const int steps = doc->undoStack()->count();
        auto* watch = s.window.findChild<TextureFileWatch*>();
        QVERIFY(watch);
        QVERIFY(watch->files().contains(QFileInfo(wood).absoluteFilePath()));

        // Saved in place: red wood.
        std::uint64_t generation = s.viewport->latestFullFrame()->generation;
        QVERIFY(writeInPlace(wood, pngOf(dir, {0.9f, 0.1f, 0.1f})));
        QTRY_VERIFY_WITH_TIMEOUT(
            s.window.logDock()->toPlainText().contains("The file of texture wood changed on disk"),
            10000);
        FramePtr f = waitForRebuild(s, generation);
        QVERIFY(f);
        QCOMPARE(&f->state->description(), doc->snapshot().get());
        VerifyResult v = againstFreshBase(*f, doc->description());
        QVERIFY2(v.violations == 0, qPrintable(QString("%1 channels beyond ε").arg(v.violations)));
        // Rendered as an edit of the texture (and so of its materials).
        QVERIFY(f->edit);
        QVERIFY2(f->edit->kind.find("texture") != std::string::npos, f->edit->kind.c_str());
        // The fresh base really has the red texels: a texture made of the file now.
        const Texture now = Texture::make("wood", doc->description().textures.at("wood"));
        QVERIFY(now.texel(0, 0).x > 0.8 && now.texel(0, 0).y < 0.2);
        QVERIFY(!doc->isModified());
        QCOMPARE(doc->undoStack()->count(), steps);

        // Saved by rename: green wood.
        generation = f->generation;
        writeImage(
            [] {
                Image green(4, 4);
                for (auto& p : green.pixels()) p = {0.1f, 0.8f, 0.1f};
                return green;
            }(),
            wood.toStdString());
        f = waitForRebuild(s, generation);
        QVERIFY(f);
        v = againstFreshBase(*f, doc->description());
        QCOMPARE(v.violations, std::uint64_t(0));

        // Removed, the scene cannot render; put back, it renders again on its own.
        const QByteArray green = [&] {
            QFile file(wood);
            return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
        }();
        QSignalSpy failed(s.viewport, &ui::Viewport::buildFailed);
        QVERIFY(QFile::remove(wood));
        QVERIFY(failed.wait(20000));
        QVERIFY(failed.at(0).at(0).toString().contains("wood.png"));
        QVERIFY(s.window.logDock()->toPlainText().contains(
            "The file of texture wood is gone from disk"));
        closeErrorBoxes(s.window);
        generation = f->generation;
        QVERIFY(writeInPlace(wood, green));
        f = waitForRebuild(s, generation);
        QVERIFY(f);
        QCOMPARE(againstFreshBase(*f, doc->description()).violations, std::uint64_t(0));

        // The whole folder swapped by renames (an asset pack replaced): the new folder's
        // files are watched from then on.
        QDir folder(dir.path());
        QVERIFY(QDir().mkpath(dir.filePath("new")));
        for (const QString& name : QDir(dir.filePath("textures")).entryList(QDir::Files))
            QVERIFY(QFile::copy(dir.filePath("textures/" + name), dir.filePath("new/" + name)));
        generation = f->generation;
        QVERIFY(folder.rename("textures", "old") && folder.rename("new", "textures"));
        QTest::qWait(800);  // the same bytes: nothing to render again
        QCOMPARE(s.viewport->latestFullFrame()->generation, generation);
        QVERIFY(writeInPlace(wood, pngOf(dir, {0.2f, 0.3f, 0.9f})));
        f = waitForRebuild(s, generation);
        QVERIFY(f);
        QCOMPARE(againstFreshBase(*f, doc->description()).violations, std::uint64_t(0));

        // The folder removed, then made again with the file: it renders again on its own.
        const QByteArray blue = [&] {
            QFile file(wood);
            return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
        }();
        failed.clear();
        QVERIFY(folder.rename("textures", "gone"));
        QVERIFY(failed.wait(20000));
        closeErrorBoxes(s.window);
        generation = f->generation;
        QVERIFY(folder.rename("gone", "textures"));
        QVERIFY(writeInPlace(wood, blue));  // back as it was: still a file to build again
        f = waitForRebuild(s, generation);
        QVERIFY(f);
        QCOMPARE(againstFreshBase(*f, doc->description()).violations, std::uint64_t(0));

        // Another file of the folder changes nothing.
        const int lines = int(s.window.logDock()->toPlainText().count("changed on disk"));
        generation = f->generation;
        QVERIFY(writeInPlace(dir.filePath("textures/unused.png"), pngOf(dir, {0.5f, 0.5f, 0.5f})));
        QTest::qWait(800);
        QCOMPARE(int(s.window.logDock()->toPlainText().count("changed on disk")), lines);
        QCOMPARE(s.viewport->latestFullFrame()->generation, generation);
    }
};

QTEST_MAIN(StudioTextureFilesTest)
#include "studio_texture_files_test.moc"
