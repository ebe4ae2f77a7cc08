// SPDX-License-Identifier: MIT
//
// The interp additions to a frame's `--stats` JSON (render/stats.h has the base keys):
// pixels.{interpolate, slow, fast, background}, slow_reasons, interpolants, unique_rays,
// memory, time_split_ms and reprojection (the fast path, SPEC 5), and verify when the frame
// was checked against the base tracer; and the cache's memory after the frame (SPEC 7):
// memory_bytes (live, by kind and total), memory_reserved_bytes, memory_peak_bytes (before
// the sweep), memory_limit_bytes, evicted_cells, evicted_interpolants, evicted_samples and
// sweep_ms.
#pragma once

#include <nlohmann/json.hpp>

#include "interp/interp_renderer.h"
#include "interp/verify.h"

namespace irt {

/// Adds the interp keys to `frameJson` (from frameStatsJson).
void addInterpStats(nlohmann::json& frameJson, const InterpFrame& frame,
                    const InterpTotals& totals);

/// Adds the memory keys of one frame (also part of addInterpStats).
void addMemoryStats(nlohmann::json& frameJson, const MemoryFrameStats& memory);

/// A frame's `verify` key: `v` against a base frame that took `baseWallMs`.
nlohmann::json verifyJson(const VerifyResult& v, double baseWallMs);
/// The verify keys of a run's `summary`: `totals` summed (its maxRatio the largest, its psnr
/// unused) over frames whose base took `baseWallMs` in all.
nlohmann::json verifyTotalsJson(const VerifyResult& totals, double baseWallMs);

}  // namespace irt
