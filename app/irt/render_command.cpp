// SPDX-License-Identifier: MIT
//
// `irt render`: one frame of a scene to PNG or EXR, with optional stats JSON.
#include <cstdio>
#include <fstream>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "commands.h"
#include "render/stats.h"
#include "scene/load.h"
#include "scene/save.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace irt::cli {

void addRenderCommand(CLI::App& app, RenderArgs& args) {
    CLI::App* cmd = app.add_subcommand("render", "Render one frame of a scene");
    cmd->add_option("SCENE", args.scene, "Scene file (.json)")->required();
    cmd->add_option("--view", args.view, "Named view of the scene (default: its camera)");
    cmd->add_option("--size", args.size, "Image size WxH (default: the scene's settings)");
    cmd->add_option("--threads", args.threads, "Worker threads (default: every core)")
        ->check(CLI::Range(1, 1024));
    cmd->add_option("--out", args.out, "Output image, .png or .exr (default: SCENE-NAME.png)");
    cmd->add_option("--stats", args.stats, "Write render statistics as JSON to this file");
    cmd->add_option("--mode", args.mode, "Renderer: base (the reference Whitted tracer)")
        ->check(CLI::IsMember({"base"}));
    cmd->add_flag("--allow-outside-paths", args.allowOutsidePaths,
                  "Let the scene read texture files outside its own folder tree");
    cmd->add_flag("-q,--quiet", args.quiet, "No progress display");
}

int runRender(const RenderArgs& args) {
    namespace fs = std::filesystem;
    const fs::path out = args.out.empty() ? fs::path(fs::path(args.scene).stem().string() + ".png")
                                          : fs::path(args.out);
    if (!isWritableImagePath(out))
        throw UsageError{"--out: unsupported image type '" + out.string() + "' (use .png or .exr)"};
    std::optional<std::pair<int, int>> size;
    if (!args.size.empty())
        size = parseSize(args.size);

    LoadOptions load;
    load.allowOutsidePaths = args.allowOutsidePaths;
    const SceneDescription desc = loadScene(args.scene, load);
    const CameraDesc cameraDesc = selectView(desc, args.view);
    const int width = size ? size->first : desc.settings.width;
    const int height = size ? size->second : desc.settings.height;

    const Scene scene(desc);
    const Camera camera(cameraDesc, width, height);
    RenderOptions options;
    options.threads = args.threads;
    FrameResult frame;
    {
        TerminalProgress progress(
            "rendering " + std::to_string(width) + "x" + std::to_string(height), args.quiet);
        frame = renderBase(scene, camera, options, &progress);
    }
    writeImage(frame.image, out);

    nlohmann::json frames = nlohmann::json::array({frameStatsJson(0, frame)});
    if (!args.stats.empty()) {
        nlohmann::json stats = {{"scene", args.scene},
                                {"mode", args.mode},
                                {"width", width},
                                {"height", height},
                                {"threads", effectiveThreads(args.threads)},
                                {"frames", frames},
                                {"summary", summaryJson(frames)}};
        writeFileAtomic(args.stats, stats.dump(2) + "\n");
    }
    if (!args.quiet) {
        std::fprintf(
            stderr,
            "wrote %s: %dx%d in %.1f ms, %.2f Mrays/s (%llu eye, %llu shadow, %llu secondary)\n",
            out.string().c_str(), width, height, frame.wallMs,
            frame.rays.total() / (frame.wallMs * 1e3), (unsigned long long)frame.rays.eye,
            (unsigned long long)frame.rays.shadow, (unsigned long long)frame.rays.secondary);
    }
    return kOk;
}

}  // namespace irt::cli
