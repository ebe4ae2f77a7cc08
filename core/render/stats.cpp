// SPDX-License-Identifier: MIT
#include "render/stats.h"

namespace irt {

nlohmann::json rayCountsJson(const RayCounts& rays) {
    return {{"eye", rays.eye}, {"shadow", rays.shadow}, {"secondary", rays.secondary}};
}

nlohmann::json frameStatsJson(int index, const FrameResult& frame) {
    return {{"index", index},
            {"wall_ms", frame.wallMs},
            {"rays", rayCountsJson(frame.rays)},
            {"pixels", {{"base", frame.pixels.base}, {"total", frame.pixels.total}}},
            {"cancelled", frame.cancelled}};
}

nlohmann::json summaryJson(const nlohmann::json& frames) {
    double wall = 0.0;
    RayCounts rays;
    for (const auto& f : frames) {
        wall += f.at("wall_ms").get<double>();
        rays.eye += f.at("rays").at("eye").get<std::uint64_t>();
        rays.shadow += f.at("rays").at("shadow").get<std::uint64_t>();
        rays.secondary += f.at("rays").at("secondary").get<std::uint64_t>();
    }
    const double n = frames.empty() ? 1.0 : double(frames.size());
    const double seconds = wall / 1000.0;
    return {{"frames", frames.size()},
            {"wall_ms_total", wall},
            {"wall_ms_mean", wall / n},
            {"rays", rayCountsJson(rays)},
            {"mrays_per_second", seconds > 0 ? double(rays.total()) / seconds / 1e6 : 0.0}};
}

}  // namespace irt
