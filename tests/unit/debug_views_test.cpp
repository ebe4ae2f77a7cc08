// SPDX-License-Identifier: MIT
//
// The debug views' legends (the studio draws them over the views): the paths view's rows
// are the paths and slow reasons of the frame, in the view's own colours, most pixels first.
#include "interp/debug_views.h"

#include <gtest/gtest.h>

#include "util/error.h"

namespace irt {
namespace {

InterpFrame framedWith(std::uint64_t fast, std::uint64_t interpolate, std::uint64_t silhouette,
                       std::uint64_t shadow, std::uint64_t background) {
    InterpFrame f;
    f.paths[size_t(PixelPath::Fast)] = fast;
    f.paths[size_t(PixelPath::Interpolate)] = interpolate;
    f.paths[size_t(PixelPath::Slow)] = silhouette + shadow;
    f.paths[size_t(PixelPath::Background)] = background;
    f.reasons[size_t(SlowReason::Silhouette)] = silhouette;
    f.reasons[size_t(SlowReason::Shadow)] = shadow;
    return f;
}

TEST(DebugViewLegend, PathsListWhatTheFrameHasInTheViewsColoursMostFirst) {
    const InterpFrame f = framedWith(10, 0, 60, 20, 10);
    const std::vector<LegendEntry> rows = debugViewLegend("paths", f);
    ASSERT_EQ(rows.size(), 4u);  // no interpolated pixel: no row for them
    const glm::vec3 expected[] = {pathColour(PixelPath::Slow, SlowReason::Silhouette),
                                  pathColour(PixelPath::Slow, SlowReason::Shadow),
                                  pathColour(PixelPath::Fast, SlowReason::None),
                                  pathColour(PixelPath::Background, SlowReason::None)};
    const char* named[] = {"slow: silhouette", "slow: shadow", "fast path", "background"};
    double sum = 0.0;
    for (size_t k = 0; k < rows.size(); ++k) {
        EXPECT_EQ(rows[k].colour, expected[k]) << rows[k].label;
        EXPECT_EQ(rows[k].label.rfind(named[k], 0), 0u) << rows[k].label;
        if (k > 0) {
            EXPECT_GE(rows[k - 1].fraction, rows[k].fraction);
        }
        sum += rows[k].fraction;
    }
    EXPECT_DOUBLE_EQ(rows[0].fraction, 0.6);
    EXPECT_DOUBLE_EQ(rows[1].fraction, 0.2);
    EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(DebugViewLegend, SlowPixelsWithoutAReasonStillCount) {
    InterpFrame f = framedWith(0, 0, 3, 0, 0);
    f.paths[size_t(PixelPath::Slow)] = 4;  // one slow pixel with no reason counted
    const std::vector<LegendEntry> rows = debugViewLegend("paths", f);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_DOUBLE_EQ(rows[1].fraction, 0.25);
    EXPECT_EQ(rows[1].colour, pathColour(PixelPath::Slow, SlowReason::None));
}

TEST(DebugViewLegend, EveryViewHasOneAndAnUnknownNameIsAnError) {
    const InterpFrame f = framedWith(1, 1, 1, 1, 1);
    for (const std::string& name : debugViewNames()) {
        const std::vector<LegendEntry> rows = debugViewLegend(name, f);
        EXPECT_GE(rows.size(), 2u) << name;
    }
    EXPECT_THROW(debugViewLegend("nonsense", f), Error);
}

}  // namespace
}  // namespace irt
