// SPDX-License-Identifier: MIT
#include "render/renderer.h"

#include <chrono>
#include <vector>

#include <tbb/info.h>

#include "render/tiles.h"

namespace irt {

int effectiveThreads(int threads) {
    return threads > 0 ? threads : tbb::info::default_concurrency();
}

FrameResult renderBase(const Scene& scene, const Camera& camera, const RenderOptions& options,
                       RenderObserver* observer, const CancelToken* cancel) {
    const auto start = std::chrono::steady_clock::now();
    const int w = camera.width(), h = camera.height();
    FrameResult result;
    result.image = Image(w, h);
    // One counter per tile, summed in tile order afterwards: no sharing, no atomics.
    std::vector<RayCounts> tileRays(tileCount(w, h, options.tileSize));
    const WhittedTracer tracer(scene, cancel);  // a cancelled frame's deep trees end early
    forEachTile(w, h, options, observer, cancel, [&](const Tile& t) {
        RayCounts& counts = tileRays[t.index];
        for (int j = t.y0; j < t.y1; ++j)
            for (int i = t.x0; i < t.x1; ++i)
                result.image.at(i, j) = toPixel(tracer.traceEye(camera.eyeRay(i, j), counts));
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
