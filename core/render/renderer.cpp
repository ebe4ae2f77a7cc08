// SPDX-License-Identifier: MIT
#include "render/renderer.h"

#include <chrono>
#include <mutex>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace irt {

int effectiveThreads(int threads) {
    return threads > 0 ? threads : tbb::info::default_concurrency();
}

FrameResult renderBase(const Scene& scene, const Camera& camera, const RenderOptions& options,
                       RenderObserver* observer, const CancelToken* cancel) {
    const auto start = std::chrono::steady_clock::now();
    const int w = camera.width(), h = camera.height(), ts = std::max(1, options.tileSize);
    const int tilesX = (w + ts - 1) / ts, tilesY = (h + ts - 1) / ts;
    const int tileCount = tilesX * tilesY;

    FrameResult result;
    result.image = Image(w, h);
    // One counter per tile, summed in tile order afterwards: no sharing, no atomics.
    std::vector<RayCounts> tileRays(tileCount);
    int tilesDone = 0;  ///< guarded by progressMutex
    std::mutex progressMutex;
    const WhittedTracer tracer(scene);

    tbb::task_arena arena(effectiveThreads(options.threads));
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, tileCount, 1), [&](const auto& range) {
            for (int tile = range.begin(); tile != range.end(); ++tile) {
                if (cancel && cancel->cancelled())
                    return;
                const int x0 = (tile % tilesX) * ts, y0 = (tile / tilesX) * ts;
                RayCounts& counts = tileRays[tile];
                for (int j = y0; j < std::min(y0 + ts, h); ++j)
                    for (int i = x0; i < std::min(x0 + ts, w); ++i)
                        result.image.at(i, j) =
                            glm::vec3(tracer.traceEye(camera.eyeRay(i, j), counts));
                if (observer) {
                    std::lock_guard lock(progressMutex);
                    observer->onProgress(double(++tilesDone) / tileCount);
                }
            }
        });
    });

    for (const RayCounts& r : tileRays) result.rays += r;
    result.pixels.base = result.rays.eye;
    result.pixels.total = std::uint64_t(w) * h;
    result.cancelled = cancel && cancel->cancelled();
    result.wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace irt
