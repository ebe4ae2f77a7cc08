// SPDX-License-Identifier: MIT
//
// The `irt` subcommands: each registers its flags on the CLI11 app and runs from the
// parsed values.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/App.hpp>

namespace irt {
struct InterpOptions;
}

namespace irt::cli {

/// The interpolant cache's flags (SPEC 6 and 7), shared by render, walk and replay.
struct CacheArgs {
    double memoryLimitMb = 0.0;       ///< interp cache cap (0: none)
    int evictAge = 2;                 ///< frames a cell or sample must go unused to be evicted
    std::optional<double> minPixels;  ///< the cost model's threshold (default: InterpOptions')

    /// Registers --memory-limit, --evict-age and --min-pixels on `cmd`.
    void addTo(CLI::App* cmd);
    /// Copies the flags into `options`, leaving the defaults of those not given.
    void applyTo(InterpOptions& options) const;
};

struct RenderArgs {
    std::string scene;
    std::string view;
    std::string size;
    int threads = 0;
    std::string out;
    std::string stats;
    std::string mode = "base";
    std::optional<double> epsilon;
    bool verify = false;
    std::vector<std::string> debugViews;
    bool unsafeNoNonlinearity = false;
    CacheArgs cache;
    bool allowOutsidePaths = false;
    bool quiet = false;
};
void addRenderCommand(CLI::App& app, RenderArgs& args);
int runRender(const RenderArgs& args);

struct WalkArgs {
    std::string scene;
    std::string path;
    int frames = 0;  ///< 0: one frame per unit of the path's keyframe times
    std::string size;
    std::string mode = "interp";
    std::optional<double> epsilon;
    bool verify = false;
    std::string outDir;
    std::string stats;
    int threads = 0;
    std::vector<std::string> debugViews;
    bool noFastPath = false;
    bool specReprojection = false;
    CacheArgs cache;
    bool allowOutsidePaths = false;
    bool quiet = false;
};
void addWalkCommand(CLI::App& app, WalkArgs& args);

int runWalk(const WalkArgs& args);

struct ReplayArgs {
    std::string scene;
    std::string script;  ///< the edit script (core/edit/edit_script.h)
    std::string size;
    std::string mode = "interp";
    std::optional<double> epsilon;
    bool verify = false;
    std::string outDir;
    std::string stats;
    int threads = 0;
    bool noFastPath = false;
    bool noPixelCache = false;  ///< InterpOptions::reusePixels off
    bool noReweight = false;    ///< InterpOptions::reweightLights off
    CacheArgs cache;
    bool allowOutsidePaths = false;
    bool quiet = false;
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
