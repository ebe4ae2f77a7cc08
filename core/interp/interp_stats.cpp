// SPDX-License-Identifier: MIT
#include "interp/interp_stats.h"

#include <cmath>

namespace irt {

void addInterpStats(nlohmann::json& f, const InterpFrame& frame, const InterpTotals& t) {
    auto& pixels = f["pixels"];
    for (int p = 0; p < int(PixelPath::Count); ++p)
        pixels[pixelPathName(PixelPath(p))] = frame.paths[p];
    // The pixels taken from the last frame (InterpOptions::reusePixels), of those above.
    pixels["reused"] = frame.reusedPixels;
    pixels["relit"] = frame.relitPixels;  // of the reused: their moved lights shaded afresh
    nlohmann::json reasons = nlohmann::json::object();
    for (int r = 1; r < int(SlowReason::Count); ++r)
        reasons[slowReasonName(SlowReason(r))] = frame.reasons[r];
    f["slow_reasons"] = reasons;
    f["slow_details"] = frame.details;
    f["rays"]["sample"] = frame.sampleRays;
    nlohmann::json cost = nlohmann::json::object();
    for (int p = 0; p < int(PixelPath::Count); ++p) {
        const double n = double(frame.paths[p]);
        cost[pixelPathName(PixelPath(p))] = n > 0 ? 1e6 * frame.pathSeconds[p] / n : 0.0;
    }
    f["path_cost_us_per_pixel"] = cost;
    // SPEC 5 and the paper's Table I: where the frame's time went. Reprojection is wall
    // time (it runs before the tiles, on one thread); the rest is thread time summed over
    // the workers, builds taken out of the path that needed them.
    auto pathMs = [&](PixelPath p) {
        return 1e3 * (frame.pathSeconds[size_t(p)] - frame.buildSeconds[size_t(p)]);
    };
    double buildMs = 0.0;
    for (double b : frame.buildSeconds) buildMs += 1e3 * b;
    f["time_split_ms"] = {
        {"reprojection", 1e3 * frame.reprojectSeconds},    {"span_fill", pathMs(PixelPath::Fast)},
        {"interpolation", pathMs(PixelPath::Interpolate)}, {"slow_path", pathMs(PixelPath::Slow)},
        {"background", pathMs(PixelPath::Background)},     {"build", buildMs}};
    const ReprojectionStats& r = frame.reprojection;
    f["reprojection"] = {{"available", r.available},
                         {"last_cells", r.lastCells},
                         {"faces", r.faces},
                         {"shaft_culls", r.shaftCulls},
                         {"shaft_box_tests", r.boxTests},
                         {"culled_cells", r.culledCells},
                         {"behind_eye_culled", r.behindCulled},
                         {"culled_pieces_drawn", r.pieces},
                         {"reprojected_cells", r.reprojectedCells},
                         {"id_pixels", r.idPixels},
                         {"spans", r.spans},
                         {"id_buffer_ms", 1e3 * r.idBufferSeconds}};
    if (!r.failure.empty())
        f["reprojection"]["failure"] = r.failure;
    f["interpolants"] = {{"built", t.interpolantsBuilt},
                         {"valid", t.interpolantsValid},
                         {"invalid", t.interpolantsBuilt - t.interpolantsValid},
                         {"cells", t.cells}};
    const double savings =
        t.sampleLookups ? 1.0 - double(t.samplesTraced) / double(t.sampleLookups) : 0.0;
    f["hinted_walks"] = frame.hintedWalks;
    f["unique_rays"] = {
        {"lookups", t.sampleLookups}, {"traced", t.samplesTraced}, {"savings", savings}};
    f["memory"] = {{"linetree_bytes", t.linetreeBytes},
                   {"sample_bytes", t.sampleBytes},
                   {"ray_tree_bytes", t.rayTreeBytes},
                   {"ray_trees", t.rayTrees},
                   {"total_bytes", t.linetreeBytes + t.sampleBytes + t.rayTreeBytes}};
    addMemoryStats(f, frame.memory);
}

void addMemoryStats(nlohmann::json& f, const MemoryFrameStats& m) {
    auto kinds = [](const CacheMemory& c, std::size_t MemoryKindBytes::*field) {
        return nlohmann::json{{"cells", c.cells.*field},
                              {"interpolants", c.interpolants.*field},
                              {"samples", c.samples.*field},
                              {"ray_trees", c.rayTrees.*field},
                              {"dependencies", c.dependencies.*field}};
    };
    nlohmann::json live = kinds(m.after, &MemoryKindBytes::live);
    live["total"] = m.after.live();
    nlohmann::json reserved = kinds(m.after, &MemoryKindBytes::reserved);
    reserved["total"] = m.after.reserved();
    f["memory_bytes"] = live;
    f["memory_reserved_bytes"] = reserved;
    f["memory_peak_bytes"] = m.peakLive;
    f["memory_limit_bytes"] = m.limit;
    f["evicted_cells"] = m.evictedCells;
    f["evicted_interpolants"] = m.evictedInterpolants;
    f["evicted_samples"] = m.evictedSamples;
    f["freed_ray_trees"] = m.freedRayTrees;
    f["sweep_age"] = m.sweptToAge;
    f["sweep_ms"] = m.sweepMs;
}

namespace {

/// A number, or where JSON has none (nlohmann would write null) the word: "inf", "-inf" or
/// "nan". A PSNR is "inf" for identical images and "-inf" or "nan" where a pixel is not
/// finite; so is the largest ratio where a pixel is NaN.
nlohmann::json numberOrWord(double v) {
    if (std::isfinite(v))
        return v;
    if (std::isnan(v))
        return "nan";
    return v > 0.0 ? "inf" : "-inf";
}

}  // namespace

nlohmann::json verifyJson(const VerifyResult& v, double baseWallMs) {
    return {{"violations", v.violations},
            {"violating_pixels", v.violatingPixels},
            {"max_ratio", numberOrWord(v.maxRatio)},
            {"psnr", numberOrWord(v.psnr)},
            {"base_wall_ms", baseWallMs}};
}

nlohmann::json verifyTotalsJson(const VerifyResult& totals, double baseWallMs) {
    return {{"violations", totals.violations},
            {"violating_pixels", totals.violatingPixels},
            {"max_ratio", numberOrWord(totals.maxRatio)},
            {"base_wall_ms_total", baseWallMs}};
}

}  // namespace irt
