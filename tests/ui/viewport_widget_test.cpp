// SPDX-License-Identifier: MIT
//
// The Viewport widget on Qt's offscreen platform: it renders the sphere to a non-empty
// image that its GL pane shows, a click picks the ball and inspects the pixel, a drag
// orbits (cameraChanged) and rendering restarts and refines to the user's ε, the debug
// views change what the panes show (the linetree overlay in blue and pink), and the
// reprojection views are refused; Esc stops rendering and F5 renders again.
#include "gl/id_buffer.h"
#include "interp/debug_views.h"
#include "interp/interp_renderer.h"
#include "scene/load.h"
#include "viewport/view_pane.h"
#include "viewport/viewport.h"

#include <QAction>
#include <QApplication>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTest>

using namespace irt;
using namespace irt::ui;

Q_DECLARE_METATYPE(irt::ui::DebugView)

namespace {

std::shared_ptr<const SceneDescription> sphere() {
    return std::make_shared<const SceneDescription>(
        loadScene(std::string(IRT_SOURCE_DIR) + "/scenes/sphere.json"));
}

/// Waits for a refined frame; returns its statistics.
bool waitRefined(QSignalSpy& spy, ViewportStats* out, int timeoutMs = 60000) {
    QElapsedTimer t;
    t.start();
    int seen = 0;
    while (t.elapsed() < timeoutMs) {
        for (; seen < spy.count(); ++seen) {
            const auto s = spy.at(seen).at(0).value<ViewportStats>();
            if (s.refined) {
                *out = s;
                return true;
            }
        }
        spy.wait(100);
    }
    return false;
}

/// Pixels of `img` that are clearly blue (front faces) or pink (back faces).
int tinted(const QImage& img, bool pink) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const QColor c = img.pixelColor(x, y);
            if (!pink && c.blue() > 80 && c.blue() > c.red() + 40)
                ++n;
            if (pink && c.red() > 80 && c.blue() > 60 && c.green() + 30 < c.blue())
                ++n;
        }
    return n;
}

}  // namespace

class ViewportWidgetTest : public QObject {
    Q_OBJECT

private Q_SLOTS:
    void rendersPicksNavigatesAndShowsDebugViews() {
        Viewport v;
        v.resize(420, 340);
        v.show();
        QVERIFY(QTest::qWaitForWindowExposed(&v));
        auto* pane = v.findChild<ViewPane*>("viewportMainPane");
        auto* side = v.findChild<ViewPane*>("viewportSidePane");
        QVERIFY(pane && side);

        // The paper's cost-model threshold: at this pane's size the default (set for
        // full-size frames) builds too few cells to show the fast path.
        ViewportSettings settings = v.settings();
        settings.minPixels = InterpOptions::kPaperMinPixels;
        v.setSettings(settings);
        QSignalSpy stats(&v, &Viewport::frameStats);
        v.setScene(sphere(), false);
        ViewportStats s;
        QVERIFY(waitRefined(stats, &s));
        QCOMPARE(s.epsilon, v.settings().epsilon);
        QVERIFY(s.interpolantsBuilt > 0);
        const Image img = v.currentImage();
        QCOMPARE(QSize(img.width(), img.height()), v.renderSize());
        QCOMPARE(v.renderSize(), pane->size());
        // What the studio keeps of every frame for Export is the frame's own image, not a
        // copy made on the GUI thread per frame (about 100 MB at 4K; the studio review).
        QCOMPARE(v.shownImage().get(), &v.latestFullFrame()->frame.frame.image);
        const glm::vec3 c = img.at(img.width() / 2, img.height() / 2);
        QVERIFY(c.x > 0.05f && c.x > c.y);

        // The pane shows it (drawn with QPainter here: Qt 6.4's offscreen platform has no
        // OpenGL; under Xvfb the same test runs the GL drawing).
        QCOMPARE(pane->usesOpenGl(), ViewPane::openGlAvailable());
        // The run under Xvfb (ui.viewport_widget_test.opengl) is there for the GL panes.
        if (qEnvironmentVariableIsSet("IRT_EXPECT_OPENGL_PANES"))
            QVERIFY2(pane->usesOpenGl(), "the panes draw without OpenGL");
        const QImage shown = pane->grabPane();
        const QColor mid = shown.pixelColor(shown.width() / 2, shown.height() / 2);
        QVERIFY(mid.red() > 60 && mid.red() > mid.green() + 30);

        // A click without a drag picks the ball and inspects its pixel.
        QSignalSpy picked(&v, &Viewport::objectPicked);
        QSignalSpy inspected(&v, &Viewport::pixelInspected);
        QTest::mouseClick(pane, Qt::LeftButton, {}, pane->rect().center());
        QCOMPARE(picked.count(), 1);
        QCOMPARE(picked.at(0).at(0).toString(), QString("ball"));
        QCOMPARE(inspected.count(), 1);
        const auto report = inspected.at(0).at(0).value<PixelReport>();
        QCOMPARE(report.object, QString("ball"));
        QVERIFY(!report.rayTree.isEmpty());
        QTest::mouseClick(pane, Qt::LeftButton, {}, QPoint(3, 3));
        QCOMPARE(picked.count(), 2);
        QCOMPARE(picked.at(1).at(0).toString(), QString());

        // A drag orbits: cameraChanged, and rendering restarts and refines again.
        QSignalSpy moved(&v, &Viewport::cameraChanged);
        const CameraDesc before = v.camera();
        const QPoint p0 = pane->rect().center();
        QTest::mousePress(pane, Qt::LeftButton, {}, p0);
        for (int k = 1; k <= 5; ++k) QTest::mouseMove(pane, p0 + QPoint(10 * k, 0));
        QTest::mouseRelease(pane, Qt::LeftButton, {}, p0 + QPoint(50, 0));
        QVERIFY(moved.count() >= 1);
        QVERIFY(!(v.camera() == before));
        QCOMPARE(moved.last().at(0).value<CameraDesc>(), v.camera());
        QCOMPARE(picked.count(), 2);  // a drag is not a click
        stats.clear();
        QVERIFY(waitRefined(stats, &s));
        QCOMPARE(s.epsilon, v.settings().epsilon);

        // A small step of the camera: the refined frame reprojects the last one's cells and
        // some pixels take the fast path (where any OpenGL context can be had, as on every
        // machine with Mesa; without one the viewport logs that it has no fast path).
        std::string why;
        const bool gl = createHeadlessIdRasterizer(&why) != nullptr;
        CameraDesc step = v.camera();
        step.eye += 0.01 * (step.target - step.eye);
        stats.clear();
        v.setCamera(step);
        QVERIFY(waitRefined(stats, &s));
        if (gl)
            QVERIFY2(s.fast > 0.0, "no fast-path pixel after a small camera move");

        // The reprojection views are there, enabled, and show the id buffer.
        bool found = false;
        for (QAction* a : v.actions())
            if (a->text() == "Spans") {
                found = true;
                QVERIFY(a->isEnabled());
            }
        QVERIFY(found);
        if (gl) {
            const QImage image = pane->grabPane();
            v.setDebugView(DebugView::Reprojection);
            QCOMPARE(v.debugView(), DebugView::Reprojection);
            QTRY_VERIFY(pane->grabPane() != image);
            v.setDebugView(DebugView::None);
            QTRY_VERIFY(pane->grabPane() == image);
        }

        // Paths view in the main pane replaces the image, with a legend of the frame's paths
        // in the view's colours; the image itself has none.
        QVERIFY(pane->content().legend.empty());
        const QImage plain = pane->grabPane();
        v.setDebugView(DebugView::Paths);
        QTRY_VERIFY(pane->grabPane() != plain);
        const std::vector<LegendRow>& legend = pane->content().legend;
        QVERIFY(!legend.empty());
        bool interpolatedRow = false;
        const glm::vec3 interpolated = pathColour(PixelPath::Interpolate, SlowReason::None);
        for (const LegendRow& row : legend)
            if (row.text.startsWith("interpolated") &&
                row.colour == QColor(encodeSrgb8(interpolated.x), encodeSrgb8(interpolated.y),
                                     encodeSrgb8(interpolated.z)))
                interpolatedRow = true;
        QVERIFY2(interpolatedRow, "no row for the interpolated pixels in the view's colour");
        QVERIFY(side->content().legend.empty());
        // And the pane's grab shows it: white text in the lower-left corner, where the view
        // has no white (QWidget::grab leaves out what an OpenGL pane draws with QPainter).
        auto whiteLowerLeft = [](const QImage& image) {
            int n = 0;
            for (int y = image.height() / 2; y < image.height(); ++y)
                for (int x = 0; x < image.width() / 2; ++x) {
                    const QColor px = image.pixelColor(x, y);
                    n += px.red() > 235 && px.green() > 235 && px.blue() > 235 ? 1 : 0;
                }
            return n;
        };
        QCOMPARE(whiteLowerLeft(pane->content().image), 0);
        QVERIFY(whiteLowerLeft(pane->grabPane()) > 20);

        // Linetree beside the image: the side pane shows blue and pink cell outlines.
        v.setSelectedObject("ball");
        v.setDebugView(DebugView::Linetree);
        v.setSideBySide(true);
        stats.clear();
        QVERIFY(waitRefined(stats, &s));  // the narrower pane renders again
        QTRY_VERIFY(side->isVisible());
        QTRY_VERIFY_WITH_TIMEOUT(tinted(side->grabPane(), false) > 50, 10000);
        QVERIFY(side->content().legend.empty() && pane->content().legend.empty());
        QVERIFY(tinted(side->grabPane(), true) > 50);
        QVERIFY(tinted(pane->grabPane(), false) < tinted(side->grabPane(), false));

        // Error view: base is rendered on demand and the view appears.
        v.setSideBySide(false);
        stats.clear();
        QVERIFY(waitRefined(stats, &s));
        v.setDebugView(DebugView::Error);
        const QImage beforeError = pane->grabPane();
        QTRY_VERIFY_WITH_TIMEOUT(pane->grabPane() != beforeError, 30000);
    }

    void editShowsNewMaterial() {
        Viewport v;
        v.resize(320, 260);
        v.show();
        QVERIFY(QTest::qWaitForWindowExposed(&v));
        QSignalSpy stats(&v, &Viewport::frameStats);
        QSignalSpy progress(&v, &Viewport::renderProgress);
        auto scene = sphere();
        v.setScene(scene, false);
        ViewportStats s;
        QVERIFY(waitRefined(stats, &s));
        // The passes report how far they are (the studio's status bar shows it).
        QVERIFY(progress.count() > 0);
        bool done = false;
        for (const QList<QVariant>& p : progress) {
            const double f = p.at(0).toDouble();
            QVERIFY(f >= 0.0 && f <= 1.0);
            done = done || f == 1.0;
        }
        QVERIFY(done);
        const CameraDesc navigated = orbitCamera(v);
        auto edited = std::make_shared<SceneDescription>(*scene);
        edited->materials.begin()->second.diffuse = Color(0.05, 0.6, 0.05);
        stats.clear();
        v.setScene(edited, false);
        // Every frame shown after the edit has the new material.
        QVERIFY(waitRefined(stats, &s));
        const Image img = v.currentImage();
        const glm::vec3 c = img.at(img.width() / 2, img.height() / 2);
        QVERIFY(c.y > c.x);
        // The document's camera did not change, so the navigated camera stays.
        QCOMPARE(v.camera(), navigated);
    }

    void walkingStopsWhenFocusLeavesWithAKeyHeld() {
        Viewport v;
        v.resize(160, 120);
        v.show();
        QVERIFY(QTest::qWaitForWindowExposed(&v));
        v.setScene(sphere(), false);
        QApplication::setActiveWindow(&v);
        v.setFocus();
        QTRY_VERIFY(v.hasFocus());
        v.setWalkMode(true);
        QTest::keyPress(&v, Qt::Key_W);
        QTRY_VERIFY(!(v.camera() == sphere()->camera));  // walking
        // Focus goes elsewhere while W is down; its release never reaches the viewport.
        QLineEdit elsewhere;
        elsewhere.show();
        QApplication::setActiveWindow(&elsewhere);
        elsewhere.setFocus();
        QTRY_VERIFY(!v.hasFocus());
        const CameraDesc left = v.camera();
        QTest::qWait(200);  // a dozen walk steps
        QCOMPARE(v.camera(), left);
    }

    void escapeStopsRenderingAndF5RendersAgain() {
        Viewport v;
        ViewportSettings settings = v.settings();
        settings.threads = 1;  // long frames, so one is surely in flight when Esc comes
        v.setSettings(settings);
        v.resize(1600, 1200);
        v.show();
        QVERIFY(QTest::qWaitForWindowExposed(&v));
        QApplication::setActiveWindow(&v);
        v.setFocus();
        QTRY_VERIFY(v.hasFocus());
        // Showing resizes the panes, and a resize restarts rendering 60 ms later: let that
        // pass first, or it would restart after Esc (a second stop to count).
        QTest::qWait(300);
        QSignalSpy stats(&v, &Viewport::frameStats);
        QSignalSpy progress(&v, &Viewport::renderProgress);
        QSignalSpy stopped(&v, &Viewport::renderStopped);
        v.setScene(sphere(), false);
        QTRY_VERIFY_WITH_TIMEOUT(progress.count() > 0, 20000);  // a full-size pass is running
        QVERIFY(v.rendering());
        QTest::keyClick(&v, Qt::Key_Escape);
        QCOMPARE(stopped.count(), 1);
        QTRY_VERIFY_WITH_TIMEOUT(!v.rendering(), 20000);
        QTest::qWait(300);  // frames already queued arrive
        for (const QList<QVariant>& f : stats) QVERIFY(!f.at(0).value<ViewportStats>().refined);
        const int progressAfterStop = int(progress.count());
        QTest::qWait(200);
        QCOMPARE(int(progress.count()), progressAfterStop);  // and no pass runs
        // Esc again with nothing rendering says nothing.
        QTest::keyClick(&v, Qt::Key_Escape);
        QCOMPARE(stopped.count(), 1);
        // Back to every core: a setting restarts rendering, and Esc stops that too.
        settings.threads = 0;
        v.setSettings(settings);
        QVERIFY(v.rendering());
        QTest::keyClick(&v, Qt::Key_Escape);
        QCOMPARE(stopped.count(), 2);
        QTRY_VERIFY_WITH_TIMEOUT(!v.rendering(), 20000);
        // F5 renders the view again, down to ε.
        stats.clear();
        QTest::keyClick(&v, Qt::Key_F5);
        QVERIFY(v.rendering());
        ViewportStats s;
        QVERIFY(waitRefined(stats, &s, 120000));
        QCOMPARE(s.epsilon, settings.epsilon);
    }

    void escapeInWalkModeOnlyLeavesWalkMode() {
        Viewport v;
        v.resize(160, 120);
        v.show();
        QVERIFY(QTest::qWaitForWindowExposed(&v));
        QSignalSpy stopped(&v, &Viewport::renderStopped);
        v.setScene(sphere(), false);
        QApplication::setActiveWindow(&v);
        v.setFocus();
        QTRY_VERIFY(v.hasFocus());
        v.setWalkMode(true);
        QTest::keyClick(&v, Qt::Key_Escape);
        QVERIFY(!v.walkMode());
        QCOMPARE(stopped.count(), 0);
    }

private:
    static CameraDesc orbitCamera(Viewport& v) {
        auto* pane = v.findChild<ViewPane*>("viewportMainPane");
        const QPoint p0 = pane->rect().center();
        QTest::mousePress(pane, Qt::LeftButton, {}, p0);
        QTest::mouseMove(pane, p0 + QPoint(20, 0));
        QTest::mouseRelease(pane, Qt::LeftButton, {}, p0 + QPoint(20, 0));
        return v.camera();
    }
};

QTEST_MAIN(ViewportWidgetTest)
#include "viewport_widget_test.moc"
