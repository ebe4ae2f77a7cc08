// SPDX-License-Identifier: MIT
//
// A camera path played in the studio's viewport (Viewport::playPath, the Camera paths
// panel's Play), base against interp side by side: each round plays the path once in each
// mode, in a fresh viewport (nothing kept from the round before), alternating which goes
// first. Reports per mode the whole playback's frames a second, frame 1's render time and
// the mean of frames 2–n, and the interp frames' pixel paths; then base over interp for
// frames 2–n, each round's own.
//
//   irt_bench_studio_playback [scene.json] [path] [frames] [WxH] [rounds]
//
// Defaults: scenes/museum.json, its first path, 60 frames, 640x480, 2 rounds. ε is the
// scene's. Runs on Qt's offscreen platform unless QT_QPA_PLATFORM says otherwise.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "render/camera_path.h"
#include "scene/load.h"
#include "studio_bench.h"
#include "util/vector_state.h"
#include "viewport/viewport.h"

#include <QApplication>
#include <QElapsedTimer>

using namespace irt;
using namespace irt::ui;

namespace {

struct Run {
    double wallS = 0;                             ///< from playPath to the end of the playback
    std::vector<double> frameMs;                  ///< each played frame's render time
    double fast = 0, interpolated = 0, slow = 0;  ///< mean fractions, frames 2–n
    double laterMs() const {
        double sum = 0;
        for (size_t k = 1; k < frameMs.size(); ++k) sum += frameMs[k];
        return frameMs.size() > 1 ? sum / double(frameMs.size() - 1) : 0.0;
    }
};

Run play(QApplication& app, const std::shared_ptr<const SceneDescription>& scene,
         const PathDesc& path, int frames, RenderMode mode, int width, int height) {
    Viewport viewport;
    ViewportSettings settings;
    settings.mode = mode;
    settings.epsilon = scene->settings.epsilon;
    bench::showViewport(app, viewport, settings, width, height);
    // The scene's own camera first, refined, so that each mode's playback starts from a
    // built scene and an idle worker.
    viewport.openScene(scene);
    while (!viewport.upToDate()) app.processEvents(QEventLoop::WaitForMoreEvents);

    Run run;
    bool ended = false;
    QObject::connect(&viewport, &Viewport::playbackFrame, [&](int frame, int) {
        const auto f = viewport.latestFullFrame();
        run.frameMs.push_back(f->frame.frame.wallMs);
        if (frame > 1 && mode == RenderMode::Interp) {
            const double total =
                double(f->frame.frame.image.width()) * f->frame.frame.image.height();
            run.fast += double(f->frame.paths[size_t(PixelPath::Fast)]) / total;
            run.interpolated += double(f->frame.paths[size_t(PixelPath::Interpolate)]) / total;
            run.slow += double(f->frame.paths[size_t(PixelPath::Slow)]) / total;
        }
    });
    QObject::connect(&viewport, &Viewport::playbackEnded, [&] { ended = true; });
    QElapsedTimer clock;
    clock.start();
    viewport.playPath(path, frames);
    while (!ended) app.processEvents(QEventLoop::WaitForMoreEvents);
    run.wallS = double(clock.nsecsElapsed()) / 1e9;
    const double later = std::max(1, int(run.frameMs.size()) - 1);
    run.fast /= later;
    run.interpolated /= later;
    run.slow /= later;
    return run;
}

void print(int round, const char* mode, const Run& r) {
    std::printf(
        "round %d %-6s: %zu frames in %.2f s (%.1f frames a second); frame 1 %.1f ms, "
        "frames 2-n %.1f ms mean",
        round, mode, r.frameMs.size(), r.wallS, double(r.frameMs.size()) / r.wallS,
        r.frameMs.empty() ? 0.0 : r.frameMs.front(), r.laterMs());
    if (std::string(mode) == "interp")
        std::printf("; pixels fast %.1f%%, interpolated %.1f%%, slow %.1f%%", 100 * r.fast,
                    100 * r.interpolated, 100 * r.slow);
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    irt::clearUpperVectorState();  // as irt-studio does
    const std::string file = argc > 1 ? argv[1] : "scenes/museum.json";
    const std::string pathName = argc > 2 ? argv[2] : "";
    const int frames = argc > 3 ? std::atoi(argv[3]) : 60;
    int width = 640, height = 480;
    if (argc > 4 && std::sscanf(argv[4], "%dx%d", &width, &height) != 2) {
        std::fprintf(stderr, "irt_bench_studio_playback: size '%s' is not WxH\n", argv[4]);
        return 2;
    }
    const int rounds = argc > 5 ? std::atoi(argv[5]) : 2;
    if (frames < 1 || frames > kMaxPathFrames || width < 16 || height < 16 || rounds < 1) {
        std::fprintf(stderr, "irt_bench_studio_playback: frames, size or rounds out of range\n");
        return 2;
    }
    std::shared_ptr<const SceneDescription> scene;
    try {
        scene = std::make_shared<const SceneDescription>(loadScene(file));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "irt_bench_studio_playback: %s\n", e.what());
        return 1;
    }
    const PathDesc* path = nullptr;
    for (const PathDesc& p : scene->paths)
        if (pathName.empty() || p.name == pathName) {
            path = &p;
            break;
        }
    if (!path) {
        std::fprintf(stderr, "irt_bench_studio_playback: %s has no path '%s'\n", file.c_str(),
                     pathName.c_str());
        return 1;
    }
    std::printf("scene %s, path %s, %d frames at %dx%d, eps %g\n", file.c_str(), path->name.c_str(),
                frames, width, height, scene->settings.epsilon);
    for (int round = 1; round <= rounds; ++round) {
        Run base, interp;
        if (round % 2 == 1) {
            base = play(app, scene, *path, frames, RenderMode::Base, width, height);
            interp = play(app, scene, *path, frames, RenderMode::Interp, width, height);
        } else {
            interp = play(app, scene, *path, frames, RenderMode::Interp, width, height);
            base = play(app, scene, *path, frames, RenderMode::Base, width, height);
        }
        print(round, "base", base);
        print(round, "interp", interp);
        std::printf("round %d: base / interp, frames 2-n: %.2fx; whole playback: %.2fx\n", round,
                    base.laterMs() / std::max(1e-9, interp.laterMs()),
                    base.wallS / std::max(1e-9, interp.wallS));
    }
    return 0;
}
