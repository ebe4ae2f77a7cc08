// SPDX-License-Identifier: MIT
//
// The pixel cache's segment tests start and end at hit points kept as floats; a box grown
// by their slack must meet every segment whose true ends may meet the box.
#include <array>
#include <random>

#include <gtest/gtest.h>

#include "interp/float_segments.h"

namespace irt {
namespace {

Vec3 rounded(const Vec3& p) {
    return Vec3(float(p.x), float(p.y), float(p.z));
}

TEST(FloatSegments, ABoxGrownByTheSlackMeetsWhatTheTrueSegmentMeets) {
    // Segments between hits far from the origin that graze a unit box at it: a reflected
    // ray between two far walls, or a sun ray from a far floor. Found by review: the cache
    // padded the box by 10^-6 of its own coordinates, and the float ends of such a segment
    // move by 2^-24 of theirs.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), far(1e3, 1e5), graze(-3e-4, 3e-4);
    const Bounds3 box(Vec3(-0.5, -0.25, -1.0), Vec3(0.5, 0.25, 1.0));
    int met = 0, missedByTheOldPad = 0;
    for (int trial = 0; trial < 200000; ++trial) {
        // A point within a graze of the box's surface, on a random face.
        Vec3 q(unit(rng), unit(rng), unit(rng));
        q = box.lo + (q + Vec3(1.0)) * 0.5 * (box.hi - box.lo);
        const int axis = int(rng() % 3);
        q[axis] = (rng() & 1 ? box.hi[axis] : box.lo[axis]) + graze(rng);
        const Vec3 d = glm::normalize(Vec3(unit(rng), unit(rng), unit(rng)));
        const Vec3 a = q - far(rng) * d;
        const Vec3 b = q + far(rng) * d;
        const Vec3 af = rounded(a), bf = rounded(b);
        // The segment between two hits, and the ray from a hit toward a directional light.
        const std::array<bool, 2> truth{segmentMayMeet(a, b - a, 1.0, box),
                                        segmentMayMeet(a, d, kInfinity, box)};
        const std::array<bool, 2> tested{
            segmentMayMeet(af, bf - af, 1.0, grown(box, glm::max(floatSlack(af), floatSlack(bf)))),
            segmentMayMeet(af, d, kInfinity, grown(box, floatSlack(af)))};
        // The old pad: 10^-6 of the box's own coordinates.
        const Bounds3 old = grown(box, 1e-6 * (glm::abs(box.lo) + glm::abs(box.hi) + Vec3(1.0)));
        const std::array<bool, 2> oldTest{segmentMayMeet(af, bf - af, 1.0, old),
                                          segmentMayMeet(af, d, kInfinity, old)};
        for (int k = 0; k < 2; ++k) {
            if (!truth[size_t(k)])
                continue;
            ++met;
            EXPECT_TRUE(tested[size_t(k)]) << "trial " << trial << (k ? " (ray)" : " (segment)");
            missedByTheOldPad += !oldTest[size_t(k)];
        }
    }
    EXPECT_GT(met, 100000);
    // The case is real: the old pad missed some of these.
    EXPECT_GT(missedByTheOldPad, 100) << missedByTheOldPad;
}

}  // namespace
}  // namespace irt
