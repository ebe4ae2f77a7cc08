// SPDX-License-Identifier: MIT
//
// `irt walk`: a camera path of a scene rendered frame by frame, by the base tracer or
// through interpolants with the fast path of SPEC 5 (reprojection through a headless GL id
// buffer; without a GL context the frames still render, without it, after one warning).
// Writes frames and debug views to --out-dir, per-frame statistics to --stats, and with
// --verify checks every frame against base (exit status 3 on any violation).
#include <cstdio>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "commands.h"
#include "interp/debug_views.h"
#include "interp/interp_stats.h"
#include "render/camera_path.h"
#include "render/stats.h"
#include "scene/load.h"
#include "util/error.h"

namespace irt::cli {

void addWalkCommand(CLI::App& app, WalkArgs& args) {
    CLI::App* cmd = app.add_subcommand("walk", "Render a camera path of a scene (a walkthrough)");
    args.addSceneTo(cmd);
    cmd->add_option("--path", args.path, "Camera path of the scene (default: its first)")
        ->check(nonEmpty());
    cmd->add_option("--frames", args.frames,
                    "Frames, spread evenly over the path (default: one per keyframe unit)")
        ->transform(wholeRange(1, kMaxPathFrames));
    args.addSizeTo(cmd);
    cmd->add_option("--mode", args.mode,
                    "base: the reference Whitted tracer; interp: interpolants within epsilon of "
                    "base, with the reprojection fast path (default)")
        ->check(CLI::IsMember({"base", "interp"}));
    args.addEpsilonTo(cmd);
    args.interpOnly(
        cmd->add_flag("--verify", args.verify,
                      "Interp: also render base for every frame and count pixels over the bound "
                      "(exit status 3 if any)"));
    cmd->add_option("--out-dir", args.outDir,
                    "Write frame-NNNN.png (and debug views frame-NNNN.VIEW.png) into this folder")
        ->check(outputPath());
    args.addStatsTo(cmd, "per-frame statistics");
    args.interpOnly(
        cmd->add_option("--debug-view", args.debugViews,
                        "Interp, with --out-dir: also write a debug view per frame (paths, error, "
                        "bound, reprojection, spans); repeatable")
            ->check(CLI::IsMember(debugViewNames())));
    args.interpOnly(
        cmd->add_flag("--no-fast-path", args.noFastPath,
                      "Interp: no reprojection (every pixel takes the interpolate or slow path)"));
    args.interpOnly(
        cmd->add_flag("--spec-reprojection", args.specReprojection,
                      "Interp: reprojection as SPEC 5 is written: only cells whose front face the "
                      "eye is outside of (not also those whose face pair's planes it is between), "
                      "each shaft-culled up to its clipped back face (not its hit plane)"));
    args.addInputTo(cmd, "Only warnings and the final summary");
}

int runWalk(const WalkArgs& args) {
    namespace fs = std::filesystem;
    const bool interp = args.mode == "interp";
    args.checkInterpOnlyFlags(interp);
    if (!args.debugViews.empty() && args.outDir.empty())
        throw UsageError{"--debug-view needs --out-dir"};
    if (!args.outDir.empty())
        requireWritableFolder("--out-dir", args.outDir);
    args.requireStatsWritable({args.scene});
    const std::optional<std::pair<int, int>> size = args.requestedSize();

    const SceneDescription desc = loadScene(args.scene, args.loadOptions());
    if (desc.paths.empty())
        throw UsageError{args.scene +
                         ": the scene has no camera paths (see 'paths' in docs/scene-format.md)"};
    const PathDesc* path = args.path.empty() ? &desc.paths.front() : desc.findPath(args.path);
    if (!path) {
        std::string names;
        for (const PathDesc& p : desc.paths) names += (names.empty() ? "" : ", ") + p.name;
        throw UsageError{"--path: the scene has no path '" + args.path + "' (paths: " + names +
                         ")"};
    }
    const int frames = args.frames > 0 ? args.frames : defaultFrameCount(*path);
    if (frames > kMaxPathFrames)
        throw UsageError{args.scene + ": path '" + path->name + "' spans " +
                         std::to_string(frames) +
                         " frames at one frame per keyframe unit, more than " +
                         std::to_string(kMaxPathFrames) + ": give --frames"};
    FrameFiles frameFiles{"frame-", 4, 1, frames, {".png"}};
    for (const std::string& view : args.debugViews)
        frameFiles.suffixes.push_back("." + view + ".png");
    std::vector<std::filesystem::path> inputs = textureFiles(desc);
    inputs.push_back(args.scene);
    args.requireStatsWritable(inputs);  // again, now that the textures are known
    requireFramesWritable(args.outDir, frameFiles, args.stats, inputs);
    const int width = size ? size->first : desc.settings.width;
    const int height = size ? size->second : desc.settings.height;
    const double epsilon = args.epsilon.value_or(desc.settings.epsilon);

    // Every frame's camera first: one the path cannot give (its eye on its target) is the
    // scene's error, reported before anything is rendered.
    std::vector<Camera> cameras;
    cameras.reserve(size_t(std::max(frames, 0)));
    for (int k = 0; k < frames; ++k) {
        const double time = pathTime(*path, k, frames);
        try {
            cameras.emplace_back(cameraOnPath(*path, desc.camera, time), width, height);
        } catch (const Error& e) {
            char at[96];
            std::snprintf(at, sizeof at, "frame %d of %d (path time %g): ", k + 1, frames, time);
            throw SceneError(args.scene, "paths[" + std::to_string(path - desc.paths.data()) + "]",
                             0, 0, "path '" + path->name + "', " + at + e.what());
        }
    }

    const Scene scene(desc);
    RenderOptions options;
    options.threads = args.threads;
    const auto threadAllowance = allowThreads(args.threads);
    std::optional<InterpRenderer> renderer;
    std::string fastPath = "off";
    if (interp) {
        InterpOptions io;
        io.epsilon = epsilon;
        io.reprojectBetweenPlanes = !args.specReprojection;
        io.reprojectToHitPlane = !args.specReprojection;
        args.cache.applyTo(io);
        renderer.emplace(scene, io);
        if (!args.noFastPath)
            fastPath = enableFastPath(*renderer);
        if (!args.quiet)
            std::fprintf(stderr,
                         "walk '%s': %d frames at %dx%d, interp (epsilon %g), fast path: %s\n",
                         path->name.c_str(), frames, width, height, epsilon, fastPath.c_str());
    } else if (!args.quiet) {
        std::fprintf(stderr, "walk '%s': %d frames at %dx%d, base\n", path->name.c_str(), frames,
                     width, height);
    }

    FrameSequence sequence("walk", frames, args.verify);
    // Ctrl+C stops the frame being rendered; the finished ones are kept (frames, stats).
    const CancelToken* stop = &interruptToken();
    for (int k = 0; k < frames && !stop->cancelled(); ++k) {
        const std::string name = frameFiles.name(k + 1);
        const Camera& camera = cameras[size_t(k)];
        SequenceFrame f = sequence.render(
            k, scene, camera, options, renderer ? &*renderer : nullptr, epsilon,
            std::count(args.debugViews.begin(), args.debugViews.end(), "error") > 0, stop);
        if (f.cancelled)
            break;
        const FrameResult& frame = f.result();
        // Debug views are interp mode's (checked with the flags).
        for (const std::string& view : args.debugViews)
            writeImage(debugView(view, *f.interp, f.base ? &f.base->image : nullptr, epsilon),
                       fs::path(args.outDir) / (name + "." + view + ".png"));
        if (!args.outDir.empty())
            writeImage(frame.image, fs::path(args.outDir) / (name + ".png"));
        sequence.add(std::move(f.stats), frame.wallMs);
        if (!args.quiet)
            std::fprintf(stderr, "frame %d/%d: %.1f ms%s\n", k + 1, frames, frame.wallMs,
                         f.line.c_str());
    }

    if (!args.stats.empty())
        sequence.writeStats(args.stats,
                            {{"scene", args.scene},
                             {"path", path->name},
                             {"mode", args.mode},
                             {"width", width},
                             {"height", height},
                             {"threads", effectiveThreads(args.threads)},
                             {"fast_path", fastPath}},
                            interp ? &*renderer : nullptr, epsilon);
    if (!sequence.interrupted())
        std::fprintf(stderr, "walk: %d frames in %.1f ms (%.1f ms per frame)\n", frames,
                     sequence.wallMs(), sequence.wallMs() / frames);
    return sequence.finish();
}

}  // namespace irt::cli
