// SPDX-License-Identifier: MIT
//
// Ray throughput of the base tracer by ray kind, and the frame time on 1 and on N
// threads, for bench/RESULTS.md. Usage: irt_bench_rays SCENE [WxH] [repeats]
// Each kind is timed on its own: eye rays (nearest hit only), shadow rays (any hit, from
// every eye hit to every light), and full frames.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "render/renderer.h"
#include "scene/load.h"
#include "util/parallel.h"

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
}

}  // namespace

int main(int argc, char** argv) try {
    using namespace irt;
    if (argc < 2) {
        std::fprintf(stderr, "usage: irt_bench_rays SCENE [WxH] [repeats]\n");
        return 2;
    }
    const SceneDescription desc = loadScene(argv[1]);
    int w = desc.settings.width, h = desc.settings.height;
    if (argc > 2 && std::sscanf(argv[2], "%dx%d", &w, &h) != 2)
        return 2;
    const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
    const auto t0 = Clock::now();
    const Scene scene(desc);
    const double buildSeconds = seconds(t0);
    const Camera camera(desc.camera, w, h);
    const int cores = tbb::info::default_concurrency();
    std::printf("scene=%s size=%dx%d objects=%zu primitives=%d lights=%zu cores=%d build_ms=%.1f\n",
                argv[1], w, h, scene.objects().size(), scene.primitiveCount(),
                scene.lights().size(), cores, buildSeconds * 1e3);

    // Eye rays: nearest hit only; keep the hits for the shadow rays.
    std::vector<Hit> hits(size_t(w) * h);
    std::vector<char> hit(size_t(w) * h);
    double best = 1e30;
    for (int r = 0; r < repeats; ++r) {
        const auto t = Clock::now();
        parallelFor(0, h, [&](int j) {
            for (int i = 0; i < w; ++i)
                hit[size_t(j) * w + i] =
                    scene.intersect(camera.eyeRay(i, j), 0.0, kInfinity, &hits[size_t(j) * w + i]);
        });
        best = std::min(best, seconds(t));
    }
    std::printf("eye_rays=%d eye_mrays_per_s=%.2f\n", w * h, w * h / best / 1e6);

    // Shadow rays from every eye hit towards every light.
    std::atomic<long> shadowRays{0};
    best = 1e30;
    for (int r = 0; r < repeats; ++r) {
        shadowRays = 0;
        const auto t = Clock::now();
        parallelFor(0, h, [&](int j) {
            long n = 0;
            for (int i = 0; i < w; ++i) {
                if (!hit[size_t(j) * w + i])
                    continue;
                const Vec3 p = hits[size_t(j) * w + i].surface.p;
                const double eps = WhittedTracer::rayEpsilon(p);
                for (const Light& l : scene.lights()) {
                    const bool point = l.type == LightDesc::Type::Point;
                    const Vec3 d = point ? l.position - p : l.toLight;
                    const double len = glm::length(d);
                    scene.occluded({p, d / len}, eps, point ? len - eps : kInfinity);
                    ++n;
                }
            }
            shadowRays += n;
        });
        best = std::min(best, seconds(t));
    }
    std::printf("shadow_rays=%ld shadow_mrays_per_s=%.2f\n", shadowRays.load(),
                shadowRays / best / 1e6);

    // Whole frames, 1 thread and every core.
    for (int threads : {1, cores}) {
        RenderOptions options;
        options.threads = threads;
        double frameBest = 1e30;
        FrameResult f;
        for (int r = 0; r < repeats; ++r) {
            f = renderBase(scene, camera, options);
            frameBest = std::min(frameBest, f.wallMs / 1e3);
        }
        std::printf(
            "threads=%d frame_s=%.3f rays_eye=%llu rays_shadow=%llu rays_secondary=%llu "
            "all_mrays_per_s=%.2f\n",
            threads, frameBest, (unsigned long long)f.rays.eye, (unsigned long long)f.rays.shadow,
            (unsigned long long)f.rays.secondary, f.rays.total() / frameBest / 1e6);
    }
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "irt_bench_rays: %s\n", e.what());
    return 1;
}
