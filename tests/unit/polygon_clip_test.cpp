// SPDX-License-Identifier: MIT
#include "geometry/polygon_clip.h"

#include <cmath>

#include <gtest/gtest.h>

namespace irt {
namespace {

double area(const std::array<Vec2, 8>& v, int n) {
    double a = 0.0;
    for (int i = 0; i < n; ++i) a += v[i].x * v[(i + 1) % n].y - v[(i + 1) % n].x * v[i].y;
    return 0.5 * std::abs(a);
}

TEST(PolygonClip, ASquareAroundTheRectangleBecomesTheRectangle) {
    std::array<Vec2, 8> v{Vec2(-2, -2), Vec2(3, -2), Vec2(3, 4), Vec2(-2, 4)};
    const int n = clipToRect(v, 4, 0, 0, 2, 1);
    ASSERT_EQ(n, 4);
    EXPECT_DOUBLE_EQ(area(v, n), 2.0);
    for (int i = 0; i < n; ++i) {
        EXPECT_TRUE(v[i].x == 0.0 || v[i].x == 2.0) << v[i].x;
        EXPECT_TRUE(v[i].y == 0.0 || v[i].y == 1.0) << v[i].y;
    }
}

TEST(PolygonClip, EachCornerCutAddsAVertex) {
    // The diamond |x − ½| + |y − ½| ≤ 0.7 in the unit square: each square corner loses a
    // right triangle with legs 0.3, and each diamond corner is cut off by a side.
    std::array<Vec2, 8> v{Vec2(0.5, -0.2), Vec2(1.2, 0.5), Vec2(0.5, 1.2), Vec2(-0.2, 0.5)};
    const int n = clipToRect(v, 4, 0, 0, 1, 1);
    ASSERT_EQ(n, 8);
    EXPECT_NEAR(area(v, n), 1.0 - 4 * 0.5 * 0.3 * 0.3, 1e-12);
}

TEST(PolygonClip, APolygonOutsideTheRectangleVanishes) {
    std::array<Vec2, 8> v{Vec2(2, 2), Vec2(3, 2), Vec2(3, 3), Vec2(2, 3)};
    EXPECT_EQ(clipToRect(v, 4, 0, 0, 1, 1), 0);
}

}  // namespace
}  // namespace irt
