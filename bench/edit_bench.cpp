// SPDX-License-Identifier: MIT
//
// Editing with precise invalidation (SPEC 8) on the museum: for each kind of edit, a warm
// interp renderer (two frames of the scene camera, so the second one reprojects) takes the
// edit (diffScenes + applyEdit), renders the frame after it, and the base tracer renders
// the edited scene right after, side by side. Prints, per edit: the time to find the
// affected interpolants, the fraction of live interpolants dropped (and re-weighted or
// retinted), the frame after the edit against base, and the verify result of that frame;
// then the frame
// after the same edit made again once undone (a slider's later steps), against the same base.
//
// With --reuse-pixels, the renderer also keeps each pixel and what it depends on
// (InterpOptions::reusePixels, as the studio and `irt replay` run it), so the frame after the
// edit renders only the pixels the edit can reach.
//
//   irt_bench_edits [--size WxH] [--epsilon E] [--min-pixels N] [--no-fast-path]
//                   [--reuse-pixels] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edit/scene_change.h"
#include "edit/scene_document.h"
#include "gl/id_buffer.h"
#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "util/allocator.h"

using namespace irt;

namespace {

struct EditCase {
    const char* name;
    Json patch;
    bool reweight = true;
};

Json op(const char* kind, const char* path, const Json& value = nullptr) {
    Json o = {{"op", kind}, {"path", path}};
    if (!value.is_null())
        o["value"] = value;
    return Json::array({o});
}

}  // namespace

int main(int argc, char** argv) {
    irt::keepFreedFrameMemory();
    int width = 1200, height = 900;
    double epsilon = 0.1;
    double minPixels = InterpOptions{}.minPixels;
    bool fastPath = true, reusePixels = false;
    std::string jsonOut;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--size") && i + 1 < argc)
            std::sscanf(argv[++i], "%dx%d", &width, &height);
        else if (!std::strcmp(argv[i], "--epsilon") && i + 1 < argc)
            epsilon = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--min-pixels") && i + 1 < argc)
            minPixels = std::atof(argv[++i]);
        else if (!std::strcmp(argv[i], "--no-fast-path"))
            fastPath = false;
        else if (!std::strcmp(argv[i], "--reuse-pixels"))
            reusePixels = true;
        else if (!std::strcmp(argv[i], "--json") && i + 1 < argc)
            jsonOut = argv[++i];
        else {
            std::fprintf(stderr,
                         "usage: irt_bench_edits [--size WxH] [--epsilon E] [--min-pixels N] "
                         "[--no-fast-path] [--reuse-pixels] [--json FILE]\n");
            return 2;
        }
    }
    const std::vector<EditCase> cases = {
        {"material (bronze sculpture)",
         op("replace", "/materials/bronze/diffuse", {0.2, 0.5, 0.3})},
        {"material (floor)", op("replace", "/materials/floor/diffuse", {0.5, 0.45, 0.4})},
        {"material roughness (floor)", op("replace", "/materials/floor/roughness", 0.3)},
        {"light colour (lamp_west)", op("replace", "/lights/1/color", {0.4, 0.2, 0.1})},
        {"light colour (lamp_west), no re-weighting",
         op("replace", "/lights/1/color", {0.4, 0.2, 0.1}), false},
        {"light colour (sun)", op("replace", "/lights/0/color", {0.7, 0.6, 0.4})},
        {"light moved (lamp_west)", op("replace", "/lights/1/position", {-4.5, 5.0, 1.5})},
        {"light added (lamp_north)", op("add", "/lights/-",
                                        {{"name", "lamp_north"},
                                         {"type", "point"},
                                         {"position", {0.0, 5.2, -4.0}},
                                         {"color", {0.2, 0.2, 0.19}}})},
        {"light removed (lamp_east)", op("remove", "/lights/2")},
        {"object moved (pedestal_1)",
         op("add", "/objects/8/children/0/transform", {{"translate", {0.0, 0.0, 0.3}}})},
        {"object added (sphere)", op("add", "/objects/-",
                                     {{"name", "ball"},
                                      {"material", "chrome"},
                                      {"type", "sphere"},
                                      {"center", {2.0, 0.5, 2.0}},
                                      {"radius", 0.4}})},
        {"object deleted (bench_1)", op("remove", "/objects/7/children/0")},
        {"texture (floor checker colours)", op("replace", "/textures/floor_tiles/checker/colors",
                                               {{0.7, 0.7, 0.75}, {0.3, 0.3, 0.35}})},
        {"CSG (sculpture foot radius)",
         op("replace", "/objects/10/children/0/children/0/radius", 0.14)},
        {"ambient", op("replace", "/settings/ambient", {0.1, 0.09, 0.08})},
        {"background (sky)", op("replace", "/settings/background", {0.8, 0.6, 0.5})},
    };

    const SceneDocument original = SceneDocument::load(IRT_SOURCE_DIR "/scenes/museum.json");
    const Camera camera(original.description().camera, width, height);
    std::printf(
        "Scene scenes/museum.json at %dx%d, epsilon %.3g, min pixels %g, scene camera, fast "
        "path %s, pixel cache %s.\n\n",
        width, height, epsilon, minPixels, fastPath ? "on" : "off", reusePixels ? "on" : "off");
    std::printf(
        "| edit | find ms | invalidated / alive | re-weighted, retinted | frame after edit s | "
        "base s | base / after | violations |\n| --- | --- | --- | --- | --- | --- | --- "
        "| --- |\n");
    Json all = Json::array();
    for (const EditCase& c : cases) {
        SceneDocument doc = original;
        auto scene = std::make_unique<Scene>(doc.description());
        InterpOptions o;
        o.epsilon = epsilon;
        o.minPixels = minPixels;
        o.reweightLights = c.reweight;
        o.reusePixels = reusePixels;
        InterpRenderer renderer(*scene, o);
        std::string fast = "off";
        if (fastPath) {
            std::string why;
            if (auto r = createHeadlessIdRasterizer(&why)) {
                fast = r->description();
                renderer.setIdRasterizer(std::move(r));
            }
        }
        // Each frame is dropped before the next, as a viewer does: frames held at once would
        // each need fresh memory (tens of MB), and its page faults are not the renderer's.
        const double firstMs = renderer.render(camera, {}).frame.wallMs;
        const double warmMs = renderer.render(camera, {}).frame.wallMs;

        const SceneDescription before = doc.description();
        const Json beforeJson = doc.json();
        doc.apply(c.patch);
        auto next = std::make_unique<Scene>(doc.description());
        const auto t0 = std::chrono::steady_clock::now();
        const SceneChange change =
            diffScenes(beforeJson, before, *scene, doc.json(), doc.description(), *next);
        const double diffMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        const EditStats st = renderer.applyEdit(*next, change);
        scene = std::move(next);
        const InterpFrame after = renderer.render(camera, {});
        // Base twice, and its faster time: the ratio is not helped by a cold base frame.
        const double baseFirstMs = renderBase(*scene, camera, {}).wallMs;
        FrameResult base = renderBase(*scene, camera, {});
        base.wallMs = std::min(base.wallMs, baseFirstMs);
        const VerifyResult v = verifyFrame(after.frame.image, base.image, epsilon);

        // The same edit once more after undoing it (the studio's undo, then redo): the frame
        // after an edit once the renderer's buffers and caches are warm, as a slider's second
        // step finds them. Checked against the same base frame.
        auto moveTo = [&](const SceneDocument& target) {
            auto n = std::make_unique<Scene>(target.description());
            renderer.applyEdit(*n, diffScenes(doc.json(), doc.description(), *scene, target.json(),
                                              target.description(), *n));
            scene = std::move(n);
            doc = target;
        };
        const SceneDocument edited = doc;
        moveTo(original);
        renderer.render(camera, {});
        moveTo(edited);
        const InterpFrame redo = renderer.render(camera, {});
        const VerifyResult redoVerify = verifyFrame(redo.frame.image, base.image, epsilon);

        const double frac = st.alive ? double(st.invalidated) / double(st.alive) : 0.0;
        std::printf(
            "| %s | %.2f | %llu / %llu (%.1f%%) | %llu, %llu | %.3f | %.3f | %.2fx | %llu |\n",
            c.name, st.findMs, (unsigned long long)st.invalidated, (unsigned long long)st.alive,
            100.0 * frac, (unsigned long long)st.reweighted, (unsigned long long)st.retinted,
            after.frame.wallMs / 1e3, base.wallMs / 1e3, base.wallMs / after.frame.wallMs,
            (unsigned long long)v.violations);
        std::fflush(stdout);
        const double pixels = double(width) * height;
        all.push_back({{"edit", c.name},
                       {"kind", st.kind},
                       {"diff_ms", diffMs},
                       {"find_ms", st.findMs},
                       {"apply_ms", st.applyMs},
                       {"alive", st.alive},
                       {"invalidated", st.invalidated},
                       {"reweighted", st.reweighted},
                       {"retinted", st.retinted},
                       {"segment_tests", st.segmentTests},
                       {"trees_dropped", st.treesDropped},
                       {"first_frame_s", firstMs / 1e3},
                       {"warm_frame_s", warmMs / 1e3},
                       {"after_s", after.frame.wallMs / 1e3},
                       {"base_s", base.wallMs / 1e3},
                       {"fast", after.paths[size_t(PixelPath::Fast)] / pixels},
                       {"interpolate", after.paths[size_t(PixelPath::Interpolate)] / pixels},
                       {"slow", after.paths[size_t(PixelPath::Slow)] / pixels},
                       {"reused", after.reusedPixels / pixels},
                       {"pixels_kept", st.pixelsKept},
                       {"pixels_ms", st.pixelsMs},
                       {"violations", v.violations},
                       {"redo_s", redo.frame.wallMs / 1e3},
                       {"redo_violations", redoVerify.violations},
                       {"max_ratio", v.maxRatio},
                       {"fast_path", fast}});
    }
    std::printf(
        "\nPer edit, the frame before it (the second of the camera, warm) and the paths "
        "of the frame after it; then the frame after the same edit again, once undone (its "
        "violations against the same base frame):\n\n| edit | warm frame s | after: fast | "
        "interpolate | slow | reused | pixels ms | apply ms | diff ms | after redo s | base / "
        "redo | violations |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
        "| --- |\n");
    for (const Json& r : all)
        std::printf(
            "| %s | %.3f | %.1f%% | %.1f%% | %.1f%% | %.1f%% | %.1f | %.1f | %.1f | %.3f | "
            "%.2fx | %llu |\n",
            r["edit"].get<std::string>().c_str(), r["warm_frame_s"].get<double>(),
            100 * r["fast"].get<double>(), 100 * r["interpolate"].get<double>(),
            100 * r["slow"].get<double>(), 100 * r["reused"].get<double>(),
            r["pixels_ms"].get<double>(), r["apply_ms"].get<double>(), r["diff_ms"].get<double>(),
            r["redo_s"].get<double>(), r["base_s"].get<double>() / r["redo_s"].get<double>(),
            (unsigned long long)r["redo_violations"].get<std::uint64_t>());
    if (!jsonOut.empty())
        std::ofstream(jsonOut) << all.dump(1) << "\n";
    return 0;
}
