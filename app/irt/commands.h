// SPDX-License-Identifier: MIT
//
// The `irt` subcommands: each registers its flags on the CLI11 app and runs from the
// parsed values.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/App.hpp>

#include "scene/load.h"

namespace irt {
struct InterpOptions;
}

namespace irt::cli {

/// The interpolant cache's flags (SPEC 6 and 7), shared by render, walk and replay.
struct CacheArgs {
    double memoryLimitMb = 0.0;       ///< interp cache cap (0: none)
    int evictAge = 2;                 ///< frames a cell or sample must go unused to be evicted
    std::optional<double> minPixels;  ///< the cost model's threshold (default: InterpOptions')

    /// Registers --memory-limit, --evict-age and --min-pixels on `cmd`; returns them (only
    /// --mode interp has a cache).
    std::vector<CLI::Option*> addTo(CLI::App* cmd);
    /// Copies the flags into `options`, leaving the defaults of those not given.
    void applyTo(InterpOptions& options) const;
};

/// The flags that render, walk and replay share, each declared and checked once.
struct FrameArgs {
    std::string scene;
    std::string size;  ///< "WxH", or empty for the scene's settings
    int threads = 0;   ///< 0: every core
    std::optional<double> epsilon;
    std::string stats;
    CacheArgs cache;
    bool allowOutsidePaths = false;
    bool quiet = false;

    /// Registers SCENE.
    void addSceneTo(CLI::App* cmd);
    /// Registers --size and --threads.
    void addSizeTo(CLI::App* cmd);
    /// Registers --epsilon.
    void addEpsilonTo(CLI::App* cmd);
    /// Registers --stats; `what` says what the file holds ("per-frame statistics").
    void addStatsTo(CLI::App* cmd, const std::string& what);
    /// Registers the cache's flags, --allow-outside-paths and -q/--quiet (`quietHelp`).
    void addInputTo(CLI::App* cmd, const std::string& quietHelp);

    /// --size, parsed (throws UsageError); none when not given.
    std::optional<std::pair<int, int>> requestedSize() const;
    /// Throws UsageError unless --stats (if given) can be written and names none of
    /// `inputs`, the scene among them.
    void requireStatsWritable(const std::vector<std::filesystem::path>& inputs) const;
    /// How the scene is to be read.
    LoadOptions loadOptions() const;

    /// Marks `option` as one that only --mode interp reads (checkInterpOnlyFlags); returns it.
    CLI::Option* interpOnly(CLI::Option* option);
    /// Throws UsageError naming every flag given that only --mode interp reads, unless
    /// `interp`: --mode base would ignore it, and the user would not know.
    void checkInterpOnlyFlags(bool interp) const;

private:
    std::vector<const CLI::Option*> interpOnly_;
};

struct RenderArgs : FrameArgs {
    std::string view;
    std::string out;
    std::string mode = "base";
    bool verify = false;
    std::vector<std::string> debugViews;
    bool unsafeNoNonlinearity = false;
};
void addRenderCommand(CLI::App& app, RenderArgs& args);
int runRender(const RenderArgs& args);

struct WalkArgs : FrameArgs {
    std::string path;
    int frames = 0;  ///< 0: one frame per unit of the path's keyframe times
    std::string mode = "interp";
    bool verify = false;
    std::string outDir;
    std::vector<std::string> debugViews;
    bool noFastPath = false;
    bool specReprojection = false;
};
void addWalkCommand(CLI::App& app, WalkArgs& args);

int runWalk(const WalkArgs& args);

struct ReplayArgs : FrameArgs {
    std::string script;  ///< the edit script (core/edit/edit_script.h)
    std::string mode = "interp";
    bool verify = false;
    std::string outDir;
    bool noFastPath = false;
    bool noPixelCache = false;  ///< InterpOptions::reusePixels off
    bool noReweight = false;    ///< InterpOptions::reweightLights off
};
void addReplayCommand(CLI::App& app, ReplayArgs& args);
int runReplay(const ReplayArgs& args);

struct ValidateArgs {
    std::string scene;
    bool allowOutsidePaths = false;
};
void addValidateCommand(CLI::App& app, ValidateArgs& args);
int runValidate(const ValidateArgs& args);

}  // namespace irt::cli
