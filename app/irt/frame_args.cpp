// SPDX-License-Identifier: MIT
//
// The flags that render, walk and replay share (FrameArgs, CacheArgs): one declaration, one
// check and one help text each, so the three commands take them alike.
#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "commands.h"
#include "interp/interp_renderer.h"
#include "scene/load.h"

namespace irt::cli {

void FrameArgs::addSceneTo(CLI::App* cmd) {
    cmd->add_option("SCENE", scene, "Scene file (.json)")->required()->check(nonEmpty());
}

void FrameArgs::addSizeTo(CLI::App* cmd) {
    cmd->add_option("--size", size, "Image size WxH (default: the scene's settings)")
        ->check(imageSize());
    cmd->add_option("--threads", threads, "Worker threads (default: every core)")
        ->transform(wholeRange(1, kMaxThreads));
}

void FrameArgs::addEpsilonTo(CLI::App* cmd) {
    interpOnly(cmd->add_option("--epsilon", epsilon,
                               "Interp error bound: |interp - base| <= epsilon * max(base, "
                               "1/255) (default: the scene's settings)")
                   ->transform(realRange(kMinEpsilon, kMaxEpsilon)));
}

void FrameArgs::addStatsTo(CLI::App* cmd, const std::string& what) {
    cmd->add_option("--stats", stats, "Write " + what + " as JSON to this file")
        ->check(outputPath());
}

void FrameArgs::addInputTo(CLI::App* cmd, const std::string& quietHelp) {
    for (CLI::Option* option : cache.addTo(cmd)) interpOnly(option);
    cmd->add_flag("--allow-outside-paths", allowOutsidePaths,
                  "Let the scene read texture files outside its own folder tree");
    cmd->add_flag("-q,--quiet", quiet, quietHelp);
}

std::optional<std::pair<int, int>> FrameArgs::requestedSize() const {
    if (size.empty())
        return std::nullopt;
    return parseSize(size);
}

void FrameArgs::requireStatsWritable(const std::vector<std::filesystem::path>& inputs) const {
    if (stats.empty())
        return;
    requireWritableFile("--stats", stats);
    requireNotAnInput("--stats", stats, inputs);
}

CLI::Option* FrameArgs::interpOnly(CLI::Option* option) {
    interpOnly_.push_back(option);
    return option;
}

void FrameArgs::checkInterpOnlyFlags(bool interp) const {
    if (interp)
        return;
    std::vector<std::string> given;
    for (const CLI::Option* option : interpOnly_)
        if (option->count() > 0)
            given.push_back(option->get_name());
    if (given.empty())
        return;
    std::string names = given.front();
    for (std::size_t k = 1; k < given.size(); ++k)
        names += (k + 1 == given.size() ? " and " : ", ") + given[k];
    throw UsageError{names + (given.size() == 1 ? " needs" : " need") +
                     " --mode interp (--mode base would ignore " +
                     (given.size() == 1 ? "it" : "them") + ")"};
}

LoadOptions FrameArgs::loadOptions() const {
    LoadOptions load;
    load.allowOutsidePaths = allowOutsidePaths;
    return load;
}

std::vector<CLI::Option*> CacheArgs::addTo(CLI::App* cmd) {
    return {
        cmd->add_option("--memory-limit", memoryLimitMb,
                        "Interp: cap the interpolant cache at this many MB (MiB), evicting what "
                        "recent frames did not use (default: no cap)")
            ->transform(realRange(0.0, 1e9)),
        cmd->add_option("--evict-age", evictAge,
                        "Interp: evict first the cells and samples unused for this many frames; "
                        "if the cap needs more, whatever the last frame did not use (default 2)")
            ->transform(wholeRange(1, 1000000)),
        cmd->add_option("--min-pixels", minPixels,
                        "Interp cost model: build an interpolant only for a cell expected to "
                        "cover at least this many pixels; fewer are traced (default " +
                            formatReal(InterpOptions{}.minPixels) + ")")
            ->transform(realRange(0.0, 1e9)),
    };
}

void CacheArgs::applyTo(InterpOptions& options) const {
    options.memoryLimitBytes = std::size_t(memoryLimitMb * 1024.0 * 1024.0);
    options.evictAge = evictAge;
    if (minPixels)
        options.minPixels = *minPixels;
}

}  // namespace irt::cli
