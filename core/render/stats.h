// SPDX-License-Identifier: MIT
//
// The `--stats` JSON of irt render (and, later, walk and replay):
//   {"frames": [{"index", "wall_ms", "rays": {"eye", "shadow", "secondary"},
//                "pixels": {"base", "total"}}],
//    "summary": {"frames", "wall_ms_total", "wall_ms_mean", "rays": {...},
//                "mrays_per_second", ...}}
// Frames and the summary are JSON objects so that later modes add keys without breaking
// readers; every key written today keeps its meaning.
#pragma once

#include <nlohmann/json.hpp>

#include "render/renderer.h"

namespace irt {

nlohmann::json rayCountsJson(const RayCounts& rays);

/// One entry of "frames".
nlohmann::json frameStatsJson(int index, const FrameResult& frame);

/// The "summary" over the entries of "frames" (sums and means of what they hold).
nlohmann::json summaryJson(const nlohmann::json& frames);

}  // namespace irt
