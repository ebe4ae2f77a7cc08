// SPDX-License-Identifier: MIT
//
// `irt render`: one frame of a scene to PNG or EXR, by the base tracer or through
// interpolants, with optional verification against base, debug views and stats JSON.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "commands.h"
#include "interp/debug_views.h"
#include "interp/interp_stats.h"
#include "render/stats.h"
#include "scene/load.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace irt::cli {
namespace {

std::filesystem::path debugViewPath(const std::filesystem::path& out, const std::string& view) {
    return out.parent_path() / (out.stem().string() + "." + view + ".png");
}

void printSummary(const FrameResult& f, const std::filesystem::path& out, int w, int h) {
    std::fprintf(stderr,
                 "wrote %s: %dx%d in %.1f ms, %.2f Mrays/s (%llu eye, %llu shadow, %llu "
                 "secondary)\n",
                 out.string().c_str(), w, h, f.wallMs, f.rays.total() / (f.wallMs * 1e3),
                 (unsigned long long)f.rays.eye, (unsigned long long)f.rays.shadow,
                 (unsigned long long)f.rays.secondary);
}

}  // namespace

void addRenderCommand(CLI::App& app, RenderArgs& args) {
    CLI::App* cmd = app.add_subcommand("render", "Render one frame of a scene");
    args.addSceneTo(cmd);
    cmd->add_option("--view", args.view, "Named view of the scene (default: its camera)")
        ->check(nonEmpty());
    args.addSizeTo(cmd);
    cmd->add_option("--out", args.out, "Output image, .png or .exr (default: SCENE-NAME.png)")
        ->check(outputPath());
    args.addStatsTo(cmd, "render statistics");
    cmd->add_option(
           "--mode", args.mode,
           "base: the reference Whitted tracer (default); interp: radiance interpolants within "
           "epsilon of base")
        ->check(CLI::IsMember({"base", "interp"}));
    args.addEpsilonTo(cmd);
    args.interpOnly(cmd->add_flag(
        "--verify", args.verify,
        "Interp: also render base and count pixels over the bound (exit status 3 if any)"));
    args.interpOnly(cmd->add_option("--debug-view", args.debugViews,
                                    "Interp: also write a debug view (paths, error, bound) next "
                                    "to --out as NAME.VIEW.png; repeatable")
                        ->check(CLI::IsMember(singleFrameDebugViewNames())));
    args.interpOnly(cmd->add_flag("--unsafe-no-nonlinearity", args.unsafeNoNonlinearity,
                                  "UNSAFE demonstration only: skip the nonlinearity test, so "
                                  "interpolated pixels may exceed epsilon"));
    args.addInputTo(cmd, "No progress display");
}

int runRender(const RenderArgs& args) {
    namespace fs = std::filesystem;
    const fs::path out = args.out.empty() ? fs::path(fs::path(args.scene).stem().string() + ".png")
                                          : fs::path(args.out);
    if (!isWritableImagePath(out))
        throw UsageError{"--out: unsupported image type '" + out.string() + "' (use .png or .exr)"};
    requireWritableFile("--out", out);
    requireNotAnInput("--out", out, {args.scene});
    args.requireStatsWritable({args.scene});
    if (!args.stats.empty())
        requireDistinct("--out", out, "--stats", args.stats);
    const bool interp = args.mode == "interp";
    args.checkInterpOnlyFlags(interp);
    // Every output is checked before any is written: a failure leaves them all as they were.
    for (const std::string& view : args.debugViews) {
        requireWritableFile("--debug-view " + view, debugViewPath(out, view));
        requireNotAnInput("--debug-view " + view, debugViewPath(out, view), {args.scene});
        if (!args.stats.empty())
            requireDistinct("--stats", args.stats, "--debug-view " + view,
                            debugViewPath(out, view));
    }
    const std::optional<std::pair<int, int>> size = args.requestedSize();

    const SceneDescription desc = loadScene(args.scene, args.loadOptions());
    // The textures the scene reads are inputs too.
    const std::vector<fs::path> textures = textureFiles(desc);
    requireNotAnInput("--out", out, textures);
    if (!args.stats.empty())
        requireNotAnInput("--stats", args.stats, textures);
    for (const std::string& view : args.debugViews)
        requireNotAnInput("--debug-view " + view, debugViewPath(out, view), textures);
    const CameraDesc cameraDesc = selectView(desc, args.view);
    const int width = size ? size->first : desc.settings.width;
    const int height = size ? size->second : desc.settings.height;
    const double epsilon = args.epsilon.value_or(desc.settings.epsilon);

    const Scene scene(desc);
    const Camera camera(cameraDesc, width, height);
    RenderOptions options;
    options.threads = args.threads;
    const auto threadAllowance = allowThreads(args.threads);
    const std::string label = "rendering " + std::to_string(width) + "x" + std::to_string(height);

    // Ctrl+C stops the render, and an unfinished image is not written.
    const CancelToken* stop = &interruptToken();
    auto interrupted = [](const FrameResult& f) {
        if (f.cancelled)
            std::fprintf(stderr, "irt: interrupted; nothing written\n");
        return f.cancelled;
    };
    // Every output is staged (written beside its file) and committed only once all are, so
    // that one that cannot be written (a full disk) leaves every old file as it was.
    std::vector<StagedFile> staged;
    std::vector<std::string> wroteViews;
    nlohmann::json frameJson;
    FrameResult frame;
    std::optional<VerifyResult> verified;
    double baseMs = 0.0;  ///< the verifying base render's
    if (!interp) {
        TerminalProgress progress(label, args.quiet);
        frame = renderBase(scene, camera, options, &progress, stop);
        frameJson = frameStatsJson(0, frame);
    } else {
        InterpOptions io;
        io.epsilon = epsilon;
        io.unsafeSkipNonlinearity = args.unsafeNoNonlinearity;
        args.cache.applyTo(io);
        if (io.unsafeSkipNonlinearity)  // even with -q: the images are not bounded
            std::fprintf(stderr,
                         "irt: WARNING: --unsafe-no-nonlinearity: interpolated pixels "
                         "are not bounded by epsilon\n");
        InterpRenderer renderer(scene, io);
        InterpFrame f;
        {
            TerminalProgress progress(label + " (interp, epsilon " + std::to_string(epsilon) + ")",
                                      args.quiet);
            f = renderer.render(camera, options, &progress, stop);
        }
        if (interrupted(f.frame))
            return interruptedStatus();
        frame = f.frame;
        frameJson = frameStatsJson(0, frame);
        addInterpStats(frameJson, f, renderer.totals());
        frameJson["epsilon"] = epsilon;
        frameJson["min_pixels"] = renderer.options().minPixels;
        std::optional<FrameResult> base;
        const bool needBase =
            args.verify || std::count(args.debugViews.begin(), args.debugViews.end(), "error") > 0;
        if (needBase) {
            TerminalProgress progress(label + " (base, to verify)", args.quiet);
            base = renderBase(scene, camera, options, &progress, stop);
        }
        if (base && interrupted(*base))
            return interruptedStatus();
        if (args.verify) {
            verified = verifyFrame(frame.image, base->image, epsilon);
            baseMs = base->wallMs;
            frameJson["verify"] = verifyJson(*verified, baseMs);
        }
        for (const std::string& view : args.debugViews) {
            const fs::path p = debugViewPath(out, view);
            staged.push_back(
                stageImage(debugView(view, f, base ? &base->image : nullptr, epsilon), p));
            wroteViews.push_back("wrote " + p.string() + " (debug view '" + view + "')");
        }
        if (!args.quiet) {
            const double n = double(width) * height;
            std::fprintf(stderr, "pixels: %.1f%% interpolated, %.1f%% slow, %.1f%% background\n",
                         100.0 * f.paths[size_t(PixelPath::Interpolate)] / n,
                         100.0 * f.paths[size_t(PixelPath::Slow)] / n,
                         100.0 * f.paths[size_t(PixelPath::Background)] / n);
        }
    }
    if (interrupted(frame))
        return interruptedStatus();
    staged.push_back(stageImage(frame.image, out));

    if (!args.stats.empty()) {
        nlohmann::json frames = nlohmann::json::array({frameJson});
        nlohmann::json summary = summaryJson(frames);
        if (verified)
            summary.update(verifyTotalsJson(*verified, baseMs));
        nlohmann::json stats = {{"scene", args.scene},
                                {"mode", args.mode},
                                {"width", width},
                                {"height", height},
                                {"threads", effectiveThreads(args.threads)},
                                {"frames", frames},
                                {"summary", summary}};
        staged.emplace_back(args.stats, stats.dump(2) + "\n");
    }
    for (StagedFile& file : staged) file.commit();
    if (!args.quiet) {
        for (const std::string& line : wroteViews) std::fprintf(stderr, "%s\n", line.c_str());
        printSummary(frame, out, width, height);
    }
    if (verified) {
        std::fprintf(
            stderr, "verify: %llu violations (%llu pixels), max ratio %.4f, PSNR %.2f dB\n",
            (unsigned long long)verified->violations, (unsigned long long)verified->violatingPixels,
            verified->maxRatio, verified->psnr);
        if (verified->violations > 0)
            return kViolations;
    }
    return kOk;
}

}  // namespace irt::cli
