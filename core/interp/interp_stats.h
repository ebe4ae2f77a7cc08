// SPDX-License-Identifier: MIT
//
// The interp additions to a frame's `--stats` JSON (render/stats.h has the base keys):
// pixels.{interpolate, slow, fast, background}, slow_reasons, interpolants, unique_rays,
// memory, time_split_ms and reprojection (the fast path, SPEC 5), and verify when the frame
// was checked against the base tracer.
#pragma once

#include <nlohmann/json.hpp>

#include "interp/interp_renderer.h"
#include "interp/verify.h"

namespace irt {

/// Adds the interp keys to `frameJson` (from frameStatsJson).
void addInterpStats(nlohmann::json& frameJson, const InterpFrame& frame,
                    const InterpTotals& totals);

nlohmann::json verifyJson(const VerifyResult& v, double baseWallMs);

}  // namespace irt
