// SPDX-License-Identifier: MIT
//
// The viewport's render controller without a window: it produces images, cancels and
// restarts on a camera change, refines down to the user's ε, never shows the old scene
// after an edit; picking, the pixel inspector and the linetree geometry on the sphere.
#include "scene/load.h"
#include "viewport/linetree_geometry.h"
#include "viewport/pixel_inspector.h"
#include "viewport/render_controller.h"

#include <QSignalSpy>
#include <QTest>
#include <stdexcept>

using namespace irt;
using namespace irt::ui;

namespace {

std::shared_ptr<const SceneDescription> sphere() {
    return std::make_shared<const SceneDescription>(
        loadScene(std::string(IRT_SOURCE_DIR) + "/scenes/sphere.json"));
}

using FramePtr = std::shared_ptr<const ViewportFrame>;

/// Calls `start` (which makes requests and returns the last one's id), then collects frames
/// until one answers that request and is refined (or the time runs out). The collector is
/// connected first: a queued signal emitted before a connection exists reaches nobody, and
/// small frames may all be out before a late connect.
std::vector<FramePtr> framesUntilRefined(RenderController& c,
                                         const std::function<std::uint64_t()>& start,
                                         int timeoutMs = 60000) {
    std::vector<FramePtr> frames;
    std::uint64_t request = 0;
    bool done = false;
    // The controller as context: the lambda runs queued on this (the GUI) thread.
    auto conn = QObject::connect(&c, &RenderController::frameReady, &c, [&](FramePtr f) {
        frames.push_back(f);
        if (request != 0 && f->request >= request && f->refined)
            done = true;
    });
    request = start();
    QElapsedTimer t;
    t.start();
    while (!done && t.elapsed() < timeoutMs) QTest::qWait(10);
    QObject::disconnect(conn);
    return frames;
}

/// The frames of `scene` at width × height, set up afresh, until one is refined.
std::vector<FramePtr> showScene(RenderController& c,
                                const std::shared_ptr<const SceneDescription>& scene, int width,
                                int height) {
    return framesUntilRefined(c, [&] {
        c.setScene(scene, false);
        return c.setView(scene->camera, width, height);
    });
}

/// `scene` with its first material green (the sphere's is red).
std::shared_ptr<const SceneDescription> withGreenMaterial(const SceneDescription& scene) {
    auto green = std::make_shared<SceneDescription>(scene);
    green->materials.begin()->second.diffuse = Color(0.05, 0.6, 0.05);
    return green;
}

}  // namespace

/// The paper's cost-model threshold: the views here are 160×120, where the default (set for
/// full-size frames) builds too few cells to show interpolants.
constexpr double kSmallViewMinPixels = InterpOptions::kPaperMinPixels;

class ViewportControllerTest : public QObject {
    Q_OBJECT

private Q_SLOTS:
    void producesNonEmptyImageAndRefinesToUserEpsilon() {
        RenderController c;
        auto scene = sphere();
        ViewportSettings s;
        s.epsilon = 0.2;
        s.minPixels = kSmallViewMinPixels;
        c.setSettings(s);
        const auto frames = showScene(c, scene, 160, 120);
        QVERIFY(!frames.empty());
        const FramePtr last = frames.back();
        QVERIFY(last->refined);
        QCOMPARE(last->mode, RenderMode::Interp);
        QCOMPARE(last->epsilon, 0.2);  // ends at the user's ε
        const Image& img = last->frame.frame.image;
        QCOMPARE(img.width(), 160);
        QCOMPARE(img.height(), 120);
        const glm::vec3 centre = img.at(80, 60);
        QVERIFY(centre.x > 0.05f && centre.x > centre.y);  // the red ball
        // The frames of the last request: a preview, then ε strictly tightening.
        std::vector<double> eps;
        bool sawPreview = false;
        for (const FramePtr& f : frames) {
            if (f->request != last->request)
                continue;
            if (f->preview) {
                QVERIFY(eps.empty());
                QCOMPARE(f->frame.frame.image.width(), 40);
                sawPreview = true;
            } else if (f->mode == RenderMode::Base) {
                QVERIFY(sawPreview && eps.empty());  // a new scene: exact base frame first
                QCOMPARE(f->frame.frame.image.width(), 160);
            } else {
                eps.push_back(f->epsilon);
            }
        }
        QVERIFY(sawPreview);
        QCOMPARE(eps, RenderController::epsilonSteps(0.2));
        QVERIFY(eps.front() > eps.back());
        // Interpolants were built and used at the final ε.
        QVERIFY(last->totals.interpolantsValid > 0);
        QVERIFY(last->frame.paths[size_t(PixelPath::Interpolate)] > 0);
    }

    void aRenderThatThrowsIsReportedAndTheNextEditRendersAgain() {
        // An exception under a render (out of memory, say; here the fast path's rasterizer
        // factory) escaped the worker thread, and std::terminate ended the studio with its
        // unsaved work (the studio review). It is reported as a scene that cannot render.
        RenderController c;
        c.setRasterizerFactory([](std::string*) -> std::unique_ptr<IdRasterizer> {
            throw std::runtime_error("no memory left for the id buffer");
        });
        ViewportSettings s;
        s.minPixels = kSmallViewMinPixels;
        c.setSettings(s);
        QSignalSpy failed(&c, &RenderController::buildFailed);
        QSignalSpy messages(&c, &RenderController::message);
        auto scene = sphere();
        c.setScene(scene, false);
        c.setView(scene->camera, 80, 60);
        QTRY_VERIFY_WITH_TIMEOUT(failed.count() == 1, 60000);
        const QString text = failed.at(0).at(1).toString();
        QVERIFY2(text.contains("The render failed: no memory left for the id buffer"),
                 qPrintable(text));
        bool logged = false;  // and the log says the fast path is off from now on
        for (const QList<QVariant>& m : messages)
            logged = logged || m.at(0).toString().contains("no fast path: no memory left");
        QVERIFY(logged);
        // The factory is not asked again (no fast path from now on): the same scene, asked
        // for again as F5 does, renders to the end.
        const auto frames = framesUntilRefined(c, [&] { return c.setScene(scene, false); });
        QVERIFY(!frames.empty() && frames.back()->refined);
        QCOMPARE(frames.back()->mode, RenderMode::Interp);
        QCOMPARE(failed.count(), 1);
    }

    void cameraChangeCancelsAndRestarts() {
        RenderController c;
        auto scene = sphere();
        ViewportSettings s;
        s.threads = 1;  // a long frame, so the first one is surely in flight
        c.setSettings(s);
        CameraDesc a = scene->camera;
        c.setView(a, 2048, 1536);  // nothing renders before the scene comes
        CameraDesc b = a;
        b.eye.x += 0.5;
        std::uint64_t idB = 0;
        std::vector<FramePtr> frames;
        // The first progress of camera a's full-size frame: request camera b at once, from
        // the GUI thread, while that frame is surely still rendering.
        connect(&c, &RenderController::progress, &c, [&](double) {
            if (idB == 0)
                idB = c.setView(b, 160, 120);
        });
        connect(&c, &RenderController::frameReady, &c, [&](FramePtr f) { frames.push_back(f); });
        c.setScene(scene, false);
        QTRY_VERIFY_WITH_TIMEOUT(idB != 0, 20000);
        QTRY_VERIFY_WITH_TIMEOUT(
            std::any_of(frames.begin(), frames.end(),
                        [&](const FramePtr& f) { return f->request == idB && f->refined; }),
            60000);
        QVERIFY(c.cancelledFrames() >= 1);
        for (const FramePtr& f : frames) {
            // Camera a's render was cut short: none of its full-size frames came out.
            QVERIFY(!(f->camera == a && !f->preview));
            if (f->request == idB)
                QVERIFY(f->camera == b);
        }
    }

    void stopCancelsTheFrameInFlightAndRendersNothingMore() {
        RenderController c;
        auto scene = sphere();
        ViewportSettings s;
        s.threads = 1;  // a long frame, so the first one is surely in flight
        c.setSettings(s);
        c.setView(scene->camera, 2048, 1536);
        bool stopped = false, wasBusy = false;
        std::vector<FramePtr> frames;
        connect(&c, &RenderController::progress, &c, [&](double) {
            if (!stopped) {
                stopped = true;
                wasBusy = c.stop();
            }
        });
        connect(&c, &RenderController::frameReady, &c, [&](FramePtr f) { frames.push_back(f); });
        QTRY_VERIFY(!c.busy());  // the requests before the scene render nothing
        const std::uint64_t id = c.setScene(scene, false);
        QVERIFY(c.busy());
        QTRY_VERIFY_WITH_TIMEOUT(stopped, 20000);
        QVERIFY(wasBusy);
        QTRY_VERIFY_WITH_TIMEOUT(!c.busy(), 20000);
        QTest::qWait(300);  // anything still queued arrives
        QVERIFY(c.cancelledFrames() >= 1);
        // Only the preview came out: the full-size frame was cut short and nothing followed.
        for (const FramePtr& f : frames) QVERIFY(f->preview);
        QVERIFY(!c.stop());  // nothing left to stop
        // The next request renders again, down to the user's ε.
        s.threads = 0;
        c.setSettings(s);
        const auto after =
            framesUntilRefined(c, [&] { return c.setView(scene->camera, 160, 120); });
        QVERIFY(!after.empty() && after.back()->refined);
        QVERIFY(after.back()->request > id);
    }

    void editNeverShowsTheOldScene() {
        RenderController c;
        auto scene = sphere();
        const auto before = showScene(c, scene, 80, 60);
        QVERIFY(!before.empty() && before.back()->refined);
        const auto edited = withGreenMaterial(*scene);  // red → green
        std::uint64_t editId = 0;
        const auto after =
            framesUntilRefined(c, [&] { return editId = c.setScene(edited, false); });
        QVERIFY(!after.empty());
        for (const FramePtr& f : after) {
            if (f->request < editId)
                continue;  // a viewport discards these (Viewport::onFrame)
            QVERIFY(f->generation > before.back()->generation);
            const Image& img = f->frame.frame.image;
            const glm::vec3 centre = img.at(img.width() / 2, img.height() / 2);
            QVERIFY2(centre.y > centre.x, "a frame after the edit shows the old material");
        }
    }

    void openingAnotherDocumentIsNoEdit() {
        RenderController c;
        auto scene = sphere();
        const auto before = showScene(c, scene, 80, 60);
        QVERIFY(!before.empty() && before.back()->refined);
        const auto other = withGreenMaterial(*scene);
        // The same change as an edit is reported as one (the renderers move onto it)...
        std::uint64_t editId = 0;
        const auto edited =
            framesUntilRefined(c, [&] { return editId = c.setScene(other, false); });
        QVERIFY(!edited.empty() && edited.back()->request >= editId);
        QVERIFY(edited.back()->edit != nullptr);
        // ...and as another document it is not: its renderers start afresh.
        std::uint64_t openId = 0;
        const auto opened = framesUntilRefined(c, [&] { return openId = c.openScene(scene); });
        QVERIFY(!opened.empty());
        int answering = 0;
        for (const FramePtr& f : opened) {
            if (f->request < openId)
                continue;
            ++answering;
            QVERIFY2(f->edit == nullptr, "a frame of another document reports an edit");
            QVERIFY(f->generation > edited.back()->generation);
            const Image& img = f->frame.frame.image;
            const glm::vec3 centre = img.at(img.width() / 2, img.height() / 2);
            QVERIFY2(centre.x > centre.y, "a frame of the opened document shows the last one");
        }
        QVERIFY(answering > 0);
    }

    void renderersAreRemadeWhenTheCostModelsThresholdChanges() {
        RenderState state(sphere(), 1);
        const auto paper = state.renderer(0.1, 0, true, kSmallViewMinPixels);
        QCOMPARE(paper->options().minPixels, kSmallViewMinPixels);
        QVERIFY(state.hasRenderer(0.1, 0, true, kSmallViewMinPixels));
        QVERIFY(!state.hasRenderer(0.1, 0, true, {}));  // {}: InterpOptions' default
        const auto fresh = state.renderer(0.1, 0, true, {});
        QVERIFY(fresh != paper);
        QCOMPARE(fresh->options().minPixels, InterpOptions{}.minPixels);
        QVERIFY(state.renderer(0.1, 0, true, {}) == fresh);  // kept while the setting holds
    }

    void pickingNamesTheSphere() {
        auto scene = sphere();
        Scene built(*scene);
        QCOMPARE(pickObject(built, scene->camera, 320, 240, 160, 120), QString("ball"));
        QCOMPARE(pickObject(built, scene->camera, 320, 240, 2, 2), QString());
    }

    void pixelInspectorAndLinetreeGeometry() {
        RenderController c;
        ViewportSettings settings;
        settings.minPixels = kSmallViewMinPixels;
        c.setSettings(settings);
        auto scene = sphere();
        const auto frames = showScene(c, scene, 160, 120);
        QVERIFY(!frames.empty() && frames.back()->renderer);
        const ViewportFrame& f = *frames.back();

        const PixelReport r = inspectPixel(f, 80, 60);
        QCOMPARE(r.object, QString("ball"));
        QVERIFY(r.path == "interpolate" || r.path == "slow");
        QVERIFY(r.rayTree.startsWith("ball, face 0"));
        QVERIFY(r.rayTree.contains("light 0: lit"));
        QVERIFY(r.cell.startsWith("face pair -z"));  // the camera looks down −z
        const PixelReport bg = inspectPixel(f, 1, 1);
        QCOMPARE(bg.path, QString("background"));
        QVERIFY(bg.object.isEmpty());

        const LinetreeGeometry g = linetreeGeometry(*f.renderer, 0);
        QVERIFY(!g.empty());
        QVERIFY(g.validCells > 0);
        QCOMPARE(g.front.size(), g.cells * 8);
        QCOMPARE(g.back.size(), g.cells * 8);
        // Every vertex lies on its face pair's front or back face, inside the face pair's
        // box; the face pairs are the sphere's (bounding planes at ±1).
        int checked = 0;
        for (int fp = 0; fp < 6; ++fp) {
            if (!g.shown[size_t(fp)])
                continue;
            const FacePair& p = g.facePairs[size_t(fp)];
            QVERIFY(std::abs(std::abs(p.front) - 1.0) < 1e-3);
            QVERIFY(std::abs(std::abs(p.back) - 1.0) < 1e-3);
            QVERIFY(p.front * p.back < 0);
        }
        auto onFace = [&](const glm::vec3& v, bool front) {
            for (int fp = 0; fp < 6; ++fp) {
                if (!g.shown[size_t(fp)])
                    continue;
                const FacePair& p = g.facePairs[size_t(fp)];
                const double plane = front ? p.front : p.back;
                const double tol = 1e-4;
                if (std::abs(v[p.axis] - plane) > tol)
                    continue;
                const int o = front ? 0 : 2;
                if (v[p.u] >= p.lo[size_t(o)] - tol && v[p.u] <= p.hi[size_t(o)] + tol &&
                    v[p.v] >= p.lo[size_t(o + 1)] - tol && v[p.v] <= p.hi[size_t(o + 1)] + tol)
                    return true;
            }
            return false;
        };
        for (const glm::vec3& v : g.front) {
            QVERIFY(onFace(v, true));
            ++checked;
        }
        for (const glm::vec3& v : g.back) {
            QVERIFY(onFace(v, false));
            ++checked;
        }
        QVERIFY(checked > 0);
        // Subdivision happened: more cells than the root of each shown face pair.
        int shown = 0;
        for (bool s : g.shown) shown += s;
        QVERIFY(g.cells > size_t(shown));
    }
};

QTEST_MAIN(ViewportControllerTest)
#include "viewport_controller_test.moc"
