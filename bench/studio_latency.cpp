// SPDX-License-Identifier: MIT
//
// Edit latency of the studio viewport: change a material (a new SceneDescription, as a
// material slider does), then time until the viewport hands the first updated frame to its
// pane, at the default render size of 640 × 480. Reports three moments per edit: the
// quarter-size preview, the first full-size frame (interp at ε·4, or base), and the frame
// refined to the user's ε. Each edit rebuilds the Scene and the renderers (the viewport
// drops every interpolant on an edit until the editing issue lands).
//
//   irt_bench_studio_latency [scene.json] [edits] [base|interp]
// Runs on Qt's offscreen platform unless QT_QPA_PLATFORM says otherwise.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "scene/load.h"
#include "viewport/viewport.h"

#include <QApplication>
#include <QElapsedTimer>

using namespace irt;
using namespace irt::ui;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    const std::string path = argc > 1 ? argv[1] : "scenes/museum.json";
    const int edits = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    const bool base = argc > 3 && std::string(argv[3]) == "base";

    std::shared_ptr<const SceneDescription> scene;
    try {
        scene = std::make_shared<const SceneDescription>(loadScene(path));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "irt_bench_studio_latency: %s\n", e.what());
        return 1;
    }
    if (scene->materials.empty()) {
        std::fprintf(stderr, "irt_bench_studio_latency: %s has no material to edit\n",
                     path.c_str());
        return 1;
    }

    Viewport viewport;
    ViewportSettings settings;
    settings.mode = base ? RenderMode::Base : RenderMode::Interp;
    settings.epsilon = scene->settings.epsilon;
    viewport.setSettings(settings);
    viewport.show();
    // Size the window so that the render size (the main pane) is 640 × 480.
    viewport.resize(640, 480);
    app.processEvents();
    const QSize pane = viewport.renderSize();
    viewport.resize(640 + (640 - pane.width()), 480 + (480 - pane.height()));
    app.processEvents();

    bool sawPreview = false, sawFull = false, refined = false;
    double previewMs = 0, fullMs = 0, refinedMs = 0;
    QElapsedTimer clock;
    QObject::connect(&viewport, &Viewport::frameStats, [&](const ViewportStats& s) {
        const double t = double(clock.nsecsElapsed()) / 1e6;
        if (s.preview && !sawPreview) {
            sawPreview = true;
            previewMs = t;
        } else if (!s.preview && !sawFull) {
            sawFull = true;
            fullMs = t;
        }
        if (s.refined && s.width == 640 && s.height == 480) {
            refined = true;
            refinedMs = t;
        }
    });
    auto waitRefined = [&] {
        while (!refined) app.processEvents(QEventLoop::WaitForMoreEvents);
    };

    clock.start();
    viewport.setScene(scene, false);
    waitRefined();
    std::printf("scene %s, %s, render %dx%d, eps %g: first refined frame after load %.1f ms\n",
                path.c_str(), base ? "base" : "interp", viewport.renderSize().width(),
                viewport.renderSize().height(), settings.epsilon, refinedMs);

    std::vector<double> previews, fulls, refineds;
    auto edited = std::make_shared<SceneDescription>(*scene);
    for (int k = 0; k < edits; ++k) {
        MaterialDesc& m = edited->materials.begin()->second;
        m.diffuse *= (k % 2 == 0) ? 0.8 : 1.25;  // a slider step
        sawPreview = sawFull = refined = false;
        auto next = std::make_shared<const SceneDescription>(*edited);
        clock.restart();
        viewport.setScene(next, false);
        waitRefined();
        previews.push_back(previewMs);
        fulls.push_back(fullMs);
        refineds.push_back(refinedMs);
        std::printf("edit %d: preview %.1f ms, first full-size frame %.1f ms, refined %.1f ms\n",
                    k + 1, previewMs, fullMs, refinedMs);
    }
    std::printf(
        "median of %d edits: preview %.1f ms, first full-size frame %.1f ms, refined "
        "%.1f ms\n",
        edits, median(previews), median(fulls), median(refineds));
    return 0;
}
