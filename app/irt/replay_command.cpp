// SPDX-License-Identifier: MIT
//
// `irt replay`: an edit script (core/edit/edit_script.h) replayed on a scene, one frame
// after each step (SPEC 8). Frame 0 is the scene as loaded; frame k follows step k. In
// interp mode one InterpRenderer lives across the steps: after a patch the edited scene is
// built, diffScenes works out what changed from the two descriptions, applyEdit keeps the
// interpolants the change provably leaves alone, and only then does the old scene go. A
// camera step changes only the camera. Every step is applied once to a copy of the document
// before anything renders, so a bad script fails (exit 2, naming the file and the step)
// before a frame or the stats file is written. With --verify every frame is compared with a
// fresh base render of the edited scene (exit status 3 on any violation).
#include <cstdio>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "commands.h"
#include "edit/edit_script.h"
#include "edit/scene_change.h"
#include "edit/scene_document.h"
#include "interp/interp_stats.h"
#include "render/stats.h"
#include "util/error.h"

namespace irt::cli {
namespace {

/// The edited scene's render structures; a build failure is reported as the step's.
std::unique_ptr<Scene> buildEditedScene(const SceneDescription& desc, const EditScript& script,
                                        std::size_t step) {
    try {
        return std::make_unique<Scene>(desc);
    } catch (const Error& e) {  // a SceneError too: it names the scene, the edit made it
        const EditStep& s = script.steps[step];
        throw SceneError(
            script.file, s.where, s.line, s.column,
            stepLabel(script, step) + ": the edited scene cannot be built: " + e.what());
    }
}

/// The edit keys of a frame's stats (zeros for frames that made no applyEdit).
void addEditStats(nlohmann::json& fj, const EditStats& e) {
    fj["find_ms"] = e.findMs;
    fj["apply_ms"] = e.applyMs;
    fj["alive"] = e.alive;
    fj["invalidated"] = e.invalidated;
    fj["reweighted"] = e.reweighted;
    fj["retinted"] = e.retinted;
    fj["segment_tests"] = e.segmentTests;
    fj["trees_dropped"] = e.treesDropped;
    fj["last_cells_kept"] = e.lastCellsKept;
    fj["pixels_kept"] = e.pixelsKept;
    fj["pixels_ms"] = e.pixelsMs;
    fj["reset"] = e.reset;
}

}  // namespace

void addReplayCommand(CLI::App& app, ReplayArgs& args) {
    CLI::App* cmd =
        app.add_subcommand("replay", "Replay an edit script on a scene, a frame after each edit");
    args.addSceneTo(cmd);
    cmd->add_option("EDITS", args.script,
                    "Edit script (.json): {\"steps\": [{\"patch\": [...]} or {\"camera\": "
                    "{...}}, ...]}")
        ->required()
        ->check(nonEmpty());
    args.addSizeTo(cmd);
    cmd->add_option("--mode", args.mode,
                    "base: the reference Whitted tracer for every frame; interp: one "
                    "interpolant cache kept across the edits (default)")
        ->check(CLI::IsMember({"base", "interp"}));
    args.addEpsilonTo(cmd);
    args.interpOnly(
        cmd->add_flag("--verify", args.verify,
                      "Interp: also render base for every frame of the edited scene and count "
                      "pixels over the bound (exit status 3 if any)"));
    cmd->add_option("--out-dir", args.outDir, "Write frame_000.png, frame_001.png, ... here")
        ->check(outputPath());
    args.addStatsTo(cmd, "per-step statistics");
    args.interpOnly(
        cmd->add_flag("--no-fast-path", args.noFastPath,
                      "Interp: no reprojection (every pixel takes the interpolate or slow path)"));
    args.interpOnly(
        cmd->add_flag("--no-pixel-cache", args.noPixelCache,
                      "Interp: render every pixel of each frame (no reuse of the pixels an edit "
                      "cannot reach when the camera stays)"));
    args.interpOnly(
        cmd->add_flag("--no-reweight", args.noReweight,
                      "Interp: a light colour edit drops the interpolants that see the light, "
                      "and an ambient edit drops every interpolant, instead of re-weighting "
                      "them"));
    args.addInputTo(cmd, "Only warnings and the final summary");
}

int runReplay(const ReplayArgs& args) {
    namespace fs = std::filesystem;
    const bool interp = args.mode == "interp";
    args.checkInterpOnlyFlags(interp);
    if (!args.outDir.empty())
        requireWritableFolder("--out-dir", args.outDir);
    args.requireStatsWritable({args.scene, args.script});
    const std::optional<std::pair<int, int>> size = args.requestedSize();

    SceneDocument doc = SceneDocument::load(args.scene, args.loadOptions());
    const EditScript script = loadEditScript(args.script);
    const FrameFiles frameFiles{"frame_", 3, 0, int(script.steps.size()), {".png"}};
    // The frames may overwrite no input: the scene, the script, or a texture that the scene
    // or any step of the script reads.
    std::vector<fs::path> inputs = textureFiles(doc.description());
    inputs.insert(inputs.end(), {args.scene, args.script});
    // The description `scene` was built from; the document's may be ahead by camera moves.
    std::shared_ptr<const SceneDescription> desc = doc.snapshot();
    nlohmann::json descJson = doc.json();  // its canonical JSON, for diffScenes
    std::unique_ptr<Scene> scene = std::make_unique<Scene>(*desc);
    {
        // Every step must apply, validate and build before anything renders or is written.
        // Building finds what validating cannot: a texture that does not decode, a shape
        // that rounds to nothing. Each shares the textures `scene` decoded (texture.h).
        SceneDocument trial = doc;
        for (std::size_t i = 0; i < script.steps.size(); ++i) {
            const AppliedEdit applied = applyEditStep(trial, script, i);
            if (script.steps[i].kind != EditStep::Kind::Camera && !applied.cameraOnly) {
                buildEditedScene(*trial.snapshot(), script, i);
                for (fs::path& t : textureFiles(trial.description()))
                    inputs.push_back(std::move(t));
            }
        }
    }
    args.requireStatsWritable(inputs);  // again, now that the textures are known
    requireFramesWritable(args.outDir, frameFiles, args.stats, inputs);
    const SettingsDesc& settings = doc.description().settings;
    const int width = size ? size->first : settings.width;
    const int height = size ? size->second : settings.height;
    // Without --epsilon, a step that sets settings.epsilon renders from then on at its ε.
    const double loadEpsilon = args.epsilon.value_or(settings.epsilon);
    double epsilon = loadEpsilon;  // each frame's is in its stats
    const int frames = int(script.steps.size()) + 1;

    RenderOptions options;
    options.threads = args.threads;
    const auto threadAllowance = allowThreads(args.threads);
    std::optional<InterpRenderer> renderer;
    std::string fastPath = "off";
    InterpOptions io;
    io.epsilon = epsilon;
    args.cache.applyTo(io);
    io.reusePixels = !args.noPixelCache;
    io.reweightLights = !args.noReweight;
    if (interp) {
        renderer.emplace(*scene, io);
        if (!args.noFastPath)
            fastPath = enableFastPath(*renderer);
        if (!args.quiet)
            std::printf("replay %s: %d steps at %dx%d, interp (epsilon %g), fast path: %s\n",
                        args.script.c_str(), frames - 1, width, height, epsilon, fastPath.c_str());
    } else if (!args.quiet) {
        std::printf("replay %s: %d steps at %dx%d, base\n", args.script.c_str(), frames - 1, width,
                    height);
    }

    FrameSequence sequence("replay", frames, args.verify);
    double applyMs = 0.0;
    // Ctrl+C stops the frame being rendered; the finished ones are kept (frames, stats).
    const CancelToken* stop = &interruptToken();
    for (int k = 0; k < frames && !stop->cancelled(); ++k) {
        std::string kind = "load", name = "load";
        EditStats edit;
        if (k > 0) {
            const std::size_t s = std::size_t(k - 1);
            const EditStep& step = script.steps[s];
            name = step.name;
            const AppliedEdit applied = applyEditStep(doc, script, s);
            if (step.kind == EditStep::Kind::Camera || applied.cameraOnly) {
                kind = "camera";  // the render scene holds no camera: it stays
            } else {
                std::shared_ptr<const SceneDescription> next = doc.snapshot();
                std::unique_ptr<Scene> nextScene = buildEditedScene(*next, script, s);
                const SceneChange change =
                    diffScenes(descJson, *desc, *scene, doc.json(), *next, *nextScene);
                kind = change.kind();
                const double stepEpsilon = next->settings.epsilon;
                const bool newEpsilon = !args.epsilon && stepEpsilon != epsilon;
                if (newEpsilon) {
                    // Interpolants were proven against the old ε: none is kept, as when
                    // the trace depth changes.
                    kind = kind == "none" ? "epsilon" : kind + ", epsilon";
                    epsilon = stepEpsilon;
                    io.epsilon = epsilon;
                }
                // The new scene is rendered even when the diff says no ray's radiance
                // differs (objects reordered, say), as the studio does: --verify then checks
                // that claim too.
                if (renderer && newEpsilon) {
                    renderer.emplace(*nextScene, io);
                    if (!args.noFastPath && fastPath != "off")  // it warned once already
                        fastPath = enableFastPath(*renderer);
                    edit.reset = true;
                } else if (renderer) {
                    edit = renderer->applyEdit(*nextScene, change);
                }
                scene = std::move(nextScene);  // the old scene goes only now
                desc = std::move(next);
                descJson = doc.json();
            }
        }
        const Camera camera(doc.description().camera, width, height);
        SequenceFrame f = sequence.render(k, *scene, camera, options,
                                          renderer ? &*renderer : nullptr, epsilon, false, stop);
        if (f.cancelled)
            break;
        const FrameResult& frame = f.result();
        nlohmann::json& fj = f.stats;
        if (renderer) {
            addEditStats(fj, edit);
            applyMs += edit.applyMs;
            if (k > 0 && kind != "camera") {
                char buf[160];
                std::snprintf(buf, sizeof buf,
                              "; apply %.2f ms (find %.2f ms): %llu of %llu invalidated, %llu "
                              "re-weighted, %llu retinted",
                              edit.applyMs, edit.findMs, (unsigned long long)edit.invalidated,
                              (unsigned long long)edit.alive, (unsigned long long)edit.reweighted,
                              (unsigned long long)edit.retinted);
                f.line.insert(0, buf);
            }
        }
        fj["name"] = name;
        fj["kind"] = kind;
        fj["render_ms"] = frame.wallMs;
        if (!args.outDir.empty()) {
            writeImage(frame.image, fs::path(args.outDir) / (frameFiles.name(k) + ".png"));
        }
        sequence.add(std::move(fj), frame.wallMs);
        if (!args.quiet) {
            const std::string label =
                k == 0 ? std::string("load") : stepLabel(script, std::size_t(k - 1));
            std::printf("frame %d/%d, %s [%s]: %.1f ms%s\n", k, frames - 1, label.c_str(),
                        kind.c_str(), frame.wallMs, f.line.c_str());
            std::fflush(stdout);
        }
    }

    if (!args.stats.empty())
        sequence.writeStats(
            args.stats,
            {{"scene", args.scene},
             {"script", args.script},
             {"mode", args.mode},
             {"width", width},
             {"height", height},
             {"threads", effectiveThreads(args.threads)},
             {"fast_path", fastPath}},
            interp ? &*renderer : nullptr, loadEpsilon,
            interp ? nlohmann::json{{"apply_ms_total", applyMs}} : nlohmann::json::object());
    if (!sequence.interrupted())
        std::fprintf(stderr, "replay: %d steps, %d frames in %.1f ms (%.1f ms per frame)\n",
                     frames - 1, frames, sequence.wallMs(), sequence.wallMs() / frames);
    return sequence.finish();
}

}  // namespace irt::cli
