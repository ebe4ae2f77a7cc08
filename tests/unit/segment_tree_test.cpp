// SPDX-License-Identifier: MIT
// The ray segment tree of precise invalidation (SPEC 8) against a brute-force search, and
// a swept RaySegment reaching far boxes ahead of it only.
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "interp/segment_tree.h"

namespace irt {
namespace {

TEST(SegmentTree, FindsWhatBruteForceFinds) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-10.0, 10.0), size(0.0, 2.0), dir(-1.0, 1.0);
    auto randomBox = [&] {
        const Vec3 lo(u(rng), u(rng), u(rng));
        return Bounds3(lo, lo + Vec3(size(rng), size(rng), size(rng)));
    };
    std::vector<RaySegment> segments;
    for (int i = 0; i < 600; ++i) {
        const int kind = i % 3;
        if (kind == 0)
            segments.push_back(RaySegment::between(randomBox(), randomBox()));
        else if (kind == 1)
            segments.push_back(RaySegment::toPoint(randomBox(), {u(rng), u(rng), u(rng)}));
        else {
            const Vec3 d = glm::normalize(Vec3(dir(rng), dir(rng), dir(rng)));
            segments.push_back(RaySegment::sweep(randomBox(), Bounds3(d, d)));
        }
    }
    SegmentTree tree;
    // Three batches of different sizes, merged by the counter rule.
    for (auto [first, last] : {std::pair{0, 300}, std::pair{300, 450}, std::pair{450, 600}}) {
        std::vector<SegmentTree::Item> items;
        for (int i = first; i < last; ++i)
            items.push_back(
                {segments[i].bounds(), segments[i].from.center(), std::uint32_t(i), 0, 0});
        tree.add(std::move(items));
    }
    EXPECT_EQ(tree.size(), 600u);
    EXPECT_GE(tree.batchCount(), 1u);
    for (int q = 0; q < 200; ++q) {
        const Bounds3 box = randomBox();
        std::vector<bool> found(segments.size(), false);
        tree.query(box, [&](const SegmentTree::Item& it) {
            if (segments[it.entry].mayIntersect(box))
                found[it.entry] = true;
        });
        for (size_t i = 0; i < segments.size(); ++i)
            EXPECT_EQ(found[i], segments[i].mayIntersect(box))
                << "segment " << i << ", query " << q;
    }
}

TEST(RaySegment, SweepReachesFarBoxesAheadOnly) {
    const Bounds3 from(Vec3(0.0), Vec3(1.0));
    const RaySegment s = RaySegment::sweep(from, Bounds3(Vec3(1, 0, 0), Vec3(1, 0, 0)));
    EXPECT_TRUE(s.mayIntersect(Bounds3(Vec3(1000, 0.2, 0.2), Vec3(1001, 0.4, 0.4))));
    EXPECT_FALSE(s.mayIntersect(Bounds3(Vec3(-1001, 0.2, 0.2), Vec3(-1000, 0.4, 0.4))));
    EXPECT_FALSE(s.mayIntersect(Bounds3(Vec3(1000, 5, 5), Vec3(1001, 6, 6))));
    EXPECT_TRUE(s.mayIntersect(Bounds3(Vec3(0.5, 0.5, 0.5), Vec3(0.6, 0.6, 0.6))));
}

}  // namespace
}  // namespace irt
