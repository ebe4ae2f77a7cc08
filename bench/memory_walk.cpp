// SPDX-License-Identifier: MIT
//
// The museum walkthrough under a memory cap (SPEC 7, the paper's Fig. 25): renders frames
// of a scene's camera path through one InterpRenderer (the path looped to reach --frames)
// and prints one JSON object per frame: wall time, the cache's live and reserved bytes,
// evictions, sweep time and the process's RSS and peak RSS. The fast path is on, as in
// `irt walk`, when a headless GL context can be had. The cost model's threshold is the
// paper's 12 unless --min-pixels says otherwise: these frames are small, and at the default
// (set for full-size frames) they would build too little to fill a cache.
// bench/memory_bench.py drives it.
//
//   irt_bench_memory SCENE [--path walk] [--frames N] [--size WxH] [--limit-mb MB]
//                    [--evict-age N] [--threads N] [--fast-path on|off] [--min-pixels N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "gl/id_buffer.h"
#include "interp/interp_renderer.h"
#include "interp/interp_stats.h"
#include "scene/load.h"
#include "util/allocator.h"

namespace {

using namespace irt;

/// VmRSS and VmHWM of this process, in bytes.
std::pair<long, long> rss() {
    std::ifstream in("/proc/self/status");
    std::string line;
    long now = 0, peak = 0;
    while (std::getline(in, line)) {
        if (line.rfind("VmRSS:", 0) == 0)
            now = std::atol(line.c_str() + 6) * 1024;
        if (line.rfind("VmHWM:", 0) == 0)
            peak = std::atol(line.c_str() + 6) * 1024;
    }
    return {now, peak};
}

/// The path's camera at `frame` (eye and target linear between keyframes).
CameraDesc pathCamera(const SceneDescription& d, const PathDesc& p, double frame) {
    CameraDesc c = d.camera;
    const auto& keys = p.keyframes;
    std::size_t k = 0;
    while (k + 2 < keys.size() && keys[k + 1].frame <= frame) ++k;
    const KeyframeDesc& a = keys[k];
    const KeyframeDesc& b = keys[std::min(k + 1, keys.size() - 1)];
    const double t =
        b.frame > a.frame ? std::clamp((frame - a.frame) / (b.frame - a.frame), 0.0, 1.0) : 0.0;
    c.eye = a.eye + (b.eye - a.eye) * t;
    c.target = a.target + (b.target - a.target) * t;
    if (a.up)
        c.up = *a.up;
    return c;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc < 2) {
            std::fprintf(stderr, "usage: irt_bench_memory SCENE [options]\n");
            return 2;
        }
        std::string pathName = "walk";
        int frames = 60, width = 320, height = 240, threads = 0, age = 2;
        bool fastPath = true;
        double limitMb = 0.0;
        double minPixels = InterpOptions::kPaperMinPixels;
        for (int i = 2; i + 1 < argc; i += 2) {
            const std::string a = argv[i], v = argv[i + 1];
            if (a == "--path")
                pathName = v;
            else if (a == "--frames")
                frames = std::stoi(v);
            else if (a == "--size")
                std::sscanf(v.c_str(), "%dx%d", &width, &height);
            else if (a == "--limit-mb")
                limitMb = std::stod(v);
            else if (a == "--evict-age")
                age = std::stoi(v);
            else if (a == "--threads")
                threads = std::stoi(v);
            else if (a == "--min-pixels")
                minPixels = std::stod(v);
            else if (a == "--fast-path" && (v == "on" || v == "off"))
                fastPath = v == "on";
            else
                throw Error("unknown option " + a);
        }
        const SceneDescription d = loadScene(argv[1]);
        const PathDesc* path = nullptr;
        for (const PathDesc& p : d.paths)
            if (p.name == pathName)
                path = &p;
        if (!path)
            throw Error("no path named " + pathName);
        const Scene scene(d);
        InterpOptions o;
        o.epsilon = d.settings.epsilon;
        o.memoryLimitBytes = std::size_t(limitMb * 1024 * 1024);
        o.evictAge = age;
        o.minPixels = minPixels;
        irt::keepFreedFrameMemory();  // as irt walk does
        InterpRenderer r(scene, o);
        std::string fast = "off";
        if (fastPath) {
            std::string why;
            if (auto ids = createHeadlessIdRasterizer(&why)) {
                fast = ids->description();
                // One draw first, so that RSS before frame 1 includes the GL driver's own
                // memory (llvmpipe: ~80 MB of JIT and buffers), which is not the cache's.
                IdPolygon triangle;
                triangle.id = 1;
                triangle.count = 3;
                triangle.v[1] = Vec2(width, 0.0);
                triangle.v[2] = Vec2(0.0, height);
                ids->rasterize(width, height, std::span<const IdPolygon>(&triangle, 1));
                r.setIdRasterizer(std::move(ids));
            }
        }
        const long rssStart = rss().first;  // scene, BVH, GL context: before any frame
        RenderOptions ro;
        ro.threads = threads;
        const double last = path->keyframes.back().frame;
        for (int f = 0; f < frames; ++f) {
            // Looped back and forth, so the walk has no jump.
            const double period = 2 * last;
            double t = last > 0 ? std::fmod(double(f), period) : 0.0;
            if (t > last)
                t = period - t;
            const Camera cam(pathCamera(d, *path, t), width, height);
            const InterpFrame fr = r.render(cam, ro);
            nlohmann::json j;
            j["frame"] = f;
            j["wall_ms"] = fr.frame.wallMs;
            j["fast_path"] = fast;
            addMemoryStats(j, fr.memory);
            const auto [now, peak] = rss();
            j["rss_bytes"] = now;
            j["rss_start_bytes"] = rssStart;
            j["peak_rss_bytes"] = peak;
            std::printf("%s\n", j.dump().c_str());
            std::fflush(stdout);
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "irt_bench_memory: %s\n", e.what());
        return 1;
    }
}
