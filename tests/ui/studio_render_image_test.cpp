// SPDX-License-Identifier: MIT
//
// File ▸ Render Image as the user runs it: the file holds the scene rendered at the chosen
// size (the interpolant renderer within ε of the ray tracer, the ray tracer exactly), of
// the scene as it was when the render started; Cancel writes nothing; bad settings and an
// unbuildable scene are refused with a message and leave the file that was there alone.
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include "edit/scene_edits.h"
#include "image/image.h"
#include "interp/verify.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "scene/load.h"
#include "studio/document.h"
#include "studio/image_render.h"
#include "studio/main_window.h"

using namespace irt;
using namespace irt::studio;

namespace {
const QString kScenes = QStringLiteral(IRT_SOURCE_DIR "/scenes/");
const QString kData = QStringLiteral(IRT_SOURCE_DIR "/tests/data/");

Image renderedByBase(const SceneDescription& desc, int width, int height) {
    const Scene scene(desc);
    return renderBase(scene, Camera(desc.camera, width, height), RenderOptions{}).image;
}

QByteArray fileBytes(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}
}  // namespace

class StudioRenderImageTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void theFileIsWithinEpsilonOfTheRayTracerAtTheChosenSize() {
        QTemporaryDir dir;
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        ImageRenderSettings s =
            ImageRenderSettings::of(window.document()->description(), dir.filePath("sphere.exr"));
        QCOMPARE(s.width, window.document()->description().settings.width);
        s.width = 96;
        s.height = 72;
        s.epsilon = 0.1;
        QSignalSpy finished(window.imageRender(), &ImageRender::finished);
        QSignalSpy stages(window.imageRender(), &ImageRender::stage);
        QVERIFY(window.renderImage(s));
        QVERIFY(window.findChild<QProgressDialog*>("renderProgress"));
        QVERIFY(finished.wait(120000));
        QCOMPARE(finished.first().first().toString(), s.path);
        // The dialog says what it is doing before the tiles report: a big scene's build
        // (its textures, its BVH) would otherwise sit at 0% with no word.
        QCOMPARE(stages.count(), 3);
        QVERIFY(stages.at(0).at(0).toString().startsWith("Building the scene"));
        QVERIFY(stages.at(1).at(0).toString().startsWith("Rendering"));
        QVERIFY(stages.at(2).at(0).toString().startsWith("Writing"));
        QVERIFY(finished.first().at(1).toString().contains("interpolants at ε 0.1"));
        const Image written = readImage(s.path.toStdString());
        QCOMPARE(written.width(), 96);
        QCOMPARE(written.height(), 72);
        const Image base = renderedByBase(window.document()->description(), 96, 72);
        const VerifyResult v = verifyFrame(written, base, 0.1);
        QCOMPARE(v.violations, std::uint64_t(0));
        QVERIFY(v.psnr > 20.0);  // a picture of the scene, not a blank one
        QTRY_VERIFY(!window.findChild<QProgressDialog*>("renderProgress"));
        QVERIFY(!window.imageRender()->running());
    }

    void theImageIsOfTheSceneAsItWasWhenTheRenderStarted() {
        QTemporaryDir dir;
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        StudioDocument& doc = *window.document();
        const SceneDescription before = doc.description();
        ImageRenderSettings s = ImageRenderSettings::of(before, dir.filePath("base.exr"));
        s.width = 80;
        s.height = 60;
        s.interp = false;
        QSignalSpy finished(window.imageRender(), &ImageRender::finished);
        QVERIFY(window.renderImage(s));
        // An edit straight after the start: the render has its own copy of the scene.
        QVERIFY(doc.applyEdit(
            setValuePatch(doc.json(), "/materials/shiny_red/diffuse", Json::array({0.0, 0.9, 0.0})),
            "green"));
        QVERIFY(finished.wait(120000));
        const Image written = readImage(s.path.toStdString());
        const Image expected = renderedByBase(before, 80, 60);
        QVERIFY(written.pixels() == expected.pixels());
        QVERIFY(!(expected.pixels() == renderedByBase(doc.description(), 80, 60).pixels()));
    }

    void cancelWritesNothing() {
        QTemporaryDir dir;
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "museum.json", false));
        ImageRenderSettings s =
            ImageRenderSettings::of(window.document()->description(), dir.filePath("big.png"));
        s.width = 4000;
        s.height = 3000;
        QSignalSpy cancelled(window.imageRender(), &ImageRender::cancelled);
        QSignalSpy finished(window.imageRender(), &ImageRender::finished);
        QVERIFY(window.renderImage(s));
        QVERIFY(!window.renderImage(s));  // one at a time
        // Cancel mid-render: once the render reports and the dialog is up.
        QSignalSpy progressed(window.imageRender(), &ImageRender::progress);
        QVERIFY(progressed.wait(120000));
        auto* progress = window.findChild<QProgressDialog*>("renderProgress");
        QVERIFY(progress);
        QTRY_VERIFY(progress->isVisible());  // after its minimum duration
        // The dialog's Cancel button (QProgressDialog::cancel() alone does not say canceled).
        progress->findChild<QPushButton*>()->click();
        QVERIFY(!progress->isVisible());
        // Tiles in flight still report progress: the dialog must not come back for them.
        Q_EMIT window.imageRender()->progress(0.99);
        QVERIFY(!progress->isVisible());
        QVERIFY(cancelled.wait(120000));
        QCOMPARE(finished.count(), 0);
        QVERIFY(!QFile::exists(s.path));
        QVERIFY(!window.imageRender()->running());
    }

    void badSettingsAndAnUnbuildableSceneLeaveTheFileAlone() {
        QTemporaryDir dir;
        const QString existing = dir.filePath("keep.png");
        {
            QFile f(existing);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("not replaced");
        }
        MainWindow window;
        QVERIFY(window.openFile(kScenes + "sphere.json", false));
        ImageRenderSettings s = ImageRenderSettings::of(window.document()->description(), existing);
        s.width = 32;
        s.height = 24;
        ImageRenderSettings bad = s;
        bad.path = dir.filePath("out.jpg");
        QVERIFY(bad.problem().contains(".png or .exr"));
        QVERIFY(!window.renderImage(bad));
        QTRY_VERIFY(window.findChild<QMessageBox*>("errorBox"));
        bad.path = dir.filePath("no/such/folder/out.png");
        QVERIFY(bad.problem().contains("does not exist"));
        bad = s;
        bad.epsilon = 0.0;
        QVERIFY(bad.problem().contains("ε"));
        // The scene format's range, as `irt render --epsilon` holds it.
        for (double outside : {0.5 * kMinEpsilon, 2.0 * kMaxEpsilon}) {
            bad.epsilon = outside;
            QVERIFY2(bad.problem().contains("ε"), qPrintable(QString::number(outside)));
        }
        bad.epsilon = kMaxEpsilon;
        QVERIFY(bad.problem().isEmpty());
        bad.interp = false;  // the ray tracer has no ε
        QVERIFY(bad.problem().isEmpty());

        // Loads, but cannot be built: the render fails with the loader's place, writes nothing.
        QVERIFY(window.openFile(kData + "unbuildable/sphere_beyond_1e15.json", false));
        QSignalSpy failed(window.imageRender(), &ImageRender::failed);
        QVERIFY(window.renderImage(s));
        QVERIFY(failed.wait(120000));
        QVERIFY2(failed.first().first().toString().contains("sphere_beyond_1e15.json"),
                 qPrintable(failed.first().first().toString()));
        QCOMPARE(fileBytes(existing), QByteArray("not replaced"));
    }

    void theDialogStartsFromTheScenesSettingsAndNamesWhatIsWrong() {
        SceneDescription scene;
        scene.settings.width = 320;
        scene.settings.height = 200;
        scene.settings.epsilon = 0.25;
        QTemporaryDir dir;
        RenderImageDialog dialog(ImageRenderSettings::of(scene, dir.filePath("a.png")),
                                 [](const QString&) { return QString(); });
        const ImageRenderSettings shown = dialog.settings();
        QCOMPARE(shown.width, 320);
        QCOMPARE(shown.height, 200);
        QCOMPARE(shown.epsilon, 0.25);
        QVERIFY(shown.interp);
        dialog.findChild<QLineEdit*>("renderPath")->setText(dir.filePath("a.txt"));
        dialog.show();
        dialog.accept();
        QVERIFY(dialog.isVisible());  // refused: still open, saying why
        auto* problem = dialog.findChild<QLabel*>("renderProblem");
        QVERIFY(problem->isVisible());
        QVERIFY(problem->text().contains(".png or .exr"));
        // A bare name goes beside the proposed file, not into the current folder.
        dialog.findChild<QLineEdit*>("renderPath")->setText("b.png");
        QCOMPARE(dialog.settings().path, dir.filePath("b.png"));
        // A name typed without a type is a PNG; one with another type is refused above.
        dialog.findChild<QLineEdit*>("renderPath")->setText("c");
        QCOMPARE(dialog.settings().path, dir.filePath("c.png"));
        dialog.findChild<QLineEdit*>("renderPath")->setText("d.");
        QCOMPARE(dialog.settings().path, dir.filePath("d.png"));
        dialog.findChild<QLineEdit*>("renderPath")->setText("b.png");
        dialog.accept();
        QCOMPARE(dialog.result(), int(QDialog::Accepted));
    }
};

QTEST_MAIN(StudioRenderImageTest)
#include "studio_render_image_test.moc"
