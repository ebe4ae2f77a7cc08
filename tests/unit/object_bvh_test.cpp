// SPDX-License-Identifier: MIT
//
// ObjectBvh against brute force: over random object sets (clustered, flat, empty and
// coincident boxes) and random shafts of all three kinds, firstBlocker and
// forEachCandidate give exactly the brute-force answers; concurrent queries agree with
// serial ones; the hierarchy tests far fewer boxes than brute force on a large scene.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "interp/object_bvh.h"
#include "render/scene.h"

namespace irt {
namespace {

struct Gen {
    std::mt19937_64 rng;
    explicit Gen(std::uint64_t seed) : rng(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
    bool chance(double p) { return uniform(0.0, 1.0) < p; }
    Vec3 vec(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
    Bounds3 box(const Vec3& c, double size) {
        Vec3 half;
        for (int i = 0; i < 3; ++i) half[i] = chance(0.2) ? 0.0 : uniform(0.0, size);
        return {c - half, c + half};
    }
};

/// Objects in a few clusters, with flat, point-like, duplicated and empty boxes.
std::vector<Bounds3> randomObjects(Gen& g, int count) {
    std::vector<Vec3> clusters;
    for (int i = 0, n = g.integer(1, 6); i < n; ++i) clusters.push_back(g.vec(-20.0, 20.0));
    std::vector<Bounds3> objects;
    for (int i = 0; i < count; ++i) {
        const double r = g.uniform(0.0, 1.0);
        if (r < 0.03) {
            objects.push_back(Bounds3());
        } else if (r < 0.08 && !objects.empty()) {
            objects.push_back(objects[g.integer(0, static_cast<int>(objects.size()) - 1)]);
        } else {
            const Vec3 c =
                clusters[g.integer(0, static_cast<int>(clusters.size()) - 1)] + g.vec(-8.0, 8.0);
            objects.push_back(g.box(c, g.uniform(0.0, 2.0)));
        }
    }
    return objects;
}

Shaft randomShaft(Gen& g) {
    const Bounds3 a = g.box(g.vec(-20.0, 20.0), g.uniform(0.0, 3.0));
    const double r = g.uniform(0.0, 1.0);
    if (r < 0.4)
        return Shaft::between(a, g.box(g.vec(-20.0, 20.0), g.uniform(0.0, 3.0)));
    if (r < 0.8)
        return Shaft::towardsPoint(a, g.vec(-30.0, 30.0));
    Vec3 u = g.vec(-1.0, 1.0);
    u /= std::max(glm::length(u), 1e-9);
    return Shaft::alongDirection(a, u, Bounds3(Vec3(-30.0), Vec3(30.0)));
}

std::vector<int> bruteCandidates(const std::vector<Bounds3>& objects, const Shaft& shaft) {
    std::vector<int> out;
    for (int i = 0; i < static_cast<int>(objects.size()); ++i)
        if (shaft.mayIntersect(objects[i]))
            out.push_back(i);
    return out;
}

int bruteFirst(const std::vector<int>& candidates, const std::vector<int>& excluded) {
    for (int i : candidates)
        if (std::find(excluded.begin(), excluded.end(), i) == excluded.end())
            return i;
    return -1;
}

std::vector<int> randomExcluded(Gen& g, const std::vector<int>& candidates, int objectCount) {
    std::vector<int> excluded;
    for (int k = 0, n = g.integer(0, 3); k < n; ++k) {
        // Mostly candidates (the interesting case), sometimes any object.
        if (!candidates.empty() && g.chance(0.7))
            excluded.push_back(candidates[g.integer(0, static_cast<int>(candidates.size()) - 1)]);
        else
            excluded.push_back(g.integer(0, std::max(objectCount - 1, 0)));
    }
    return excluded;
}

TEST(ObjectBvh, MatchesBruteForce) {
    Gen g(31337);
    std::uint64_t queries = 0;
    for (int scene = 0; scene < 300; ++scene) {
        const int count = scene % 10 == 0 ? g.integer(0, 3) : g.integer(1, 400);
        const std::vector<Bounds3> objects = randomObjects(g, count);
        const ObjectBvh bvh(objects);
        ASSERT_EQ(bvh.objectCount(), count);
        ASSERT_LT(bvh.depth(), 100);
        for (int q = 0; q < 400; ++q, ++queries) {
            const Shaft shaft = randomShaft(g);
            const std::vector<int> expected = bruteCandidates(objects, shaft);
            std::vector<int> got;
            bvh.forEachCandidate(shaft, [&](int object) { got.push_back(object); });
            std::sort(got.begin(), got.end());
            ASSERT_EQ(got, expected) << "scene " << scene << " query " << q;

            const std::vector<int> excluded = randomExcluded(g, expected, count);
            ASSERT_EQ(bvh.firstBlocker(shaft, excluded), bruteFirst(expected, excluded))
                << "scene " << scene << " query " << q;
            ASSERT_EQ(bvh.firstBlocker(shaft, {}), expected.empty() ? -1 : expected.front());
        }
    }
    EXPECT_EQ(queries, 300u * 400u);
}

TEST(ObjectBvh, ForEachCandidateStopsWhenAsked) {
    Gen g(5);
    const std::vector<Bounds3> objects = randomObjects(g, 200);
    const ObjectBvh bvh(objects);
    const Shaft everything = Shaft::between(Bounds3(Vec3(-100.0), Vec3(100.0)), Bounds3());
    int calls = 0;
    bvh.forEachCandidate(everything, [&](int) { return ++calls < 3; });
    EXPECT_EQ(calls, 3);
    // The order is fixed by the build: two walks agree.
    std::vector<int> first, second;
    bvh.forEachCandidate(everything, [&](int o) { first.push_back(o); });
    bvh.forEachCandidate(everything, [&](int o) { second.push_back(o); });
    EXPECT_EQ(first, second);
    EXPECT_EQ(first.size(), bruteCandidates(objects, everything).size());
}

TEST(ObjectBvh, CoincidentAndDegenerateObjects) {
    // Many identical boxes (coincident centroids: the median split must cope) and flat ones.
    std::vector<Bounds3> objects(1000, Bounds3({0, 0, 0}, {1, 1, 0}));
    objects[0] = Bounds3();
    const ObjectBvh bvh(objects);
    EXPECT_LT(bvh.depth(), 100);
    const Shaft through =
        Shaft::towardsPoint(Bounds3({0.5, 0.5, -1}, {0.5, 0.5, -1}), {0.5, 0.5, 1});
    EXPECT_EQ(bvh.firstBlocker(through, {}), 1);
    const int ex[] = {1, 2, 3};
    EXPECT_EQ(bvh.firstBlocker(through, ex), 4);
    const Shaft beside = Shaft::towardsPoint(Bounds3({2, 2, -1}, {2, 2, -1}), {2, 2, 1});
    EXPECT_EQ(bvh.firstBlocker(beside, {}), -1);
    EXPECT_EQ(ObjectBvh().firstBlocker(through, {}), -1);
}

TEST(ObjectBvh, FewerBoxTestsThanBruteForce) {
    Gen g(77);
    std::vector<Bounds3> objects;
    for (int i = 0; i < 5000; ++i) objects.push_back(g.box(g.vec(-50.0, 50.0), 0.5));
    const ObjectBvh bvh(objects);
    std::uint64_t tests = 0;
    int found = 0;
    constexpr int kQueries = 2000;
    for (int q = 0; q < kQueries; ++q) {
        // Short shafts, like a cell's hit points towards a nearby light.
        const Vec3 c = g.vec(-50.0, 50.0);
        const Shaft shaft = Shaft::towardsPoint(g.box(c, 0.5), c + g.vec(-5.0, 5.0));
        found += bvh.firstBlocker(shaft, {}, &tests) >= 0;
    }
    const double perQuery = double(tests) / kQueries;
    std::printf("[ object bvh ] %.1f box tests per query over 5000 objects, %d of %d blocked\n",
                perQuery, found, kQueries);
    EXPECT_LT(perQuery, 200.0);
    EXPECT_GT(found, 0);
}

TEST(ObjectBvh, ConcurrentQueriesAgreeWithSerial) {
    Gen g(2024);
    const std::vector<Bounds3> objects = randomObjects(g, 500);
    const ObjectBvh bvh(objects);
    std::vector<Shaft> shafts;
    for (int i = 0; i < 4001; ++i) shafts.push_back(randomShaft(g));
    std::vector<int> serial;
    for (const Shaft& s : shafts) serial.push_back(bvh.firstBlocker(s, {}));

    constexpr int kThreads = 4;
    std::vector<std::vector<int>> results(kThreads, std::vector<int>(shafts.size()));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            // Each thread walks the queries in its own order (4001 is prime).
            for (std::size_t k = 0; k < shafts.size(); ++k) {
                const std::size_t i = (k * (2 * t + 1) + t) % shafts.size();
                results[t][i] = bvh.firstBlocker(shafts[i], {});
            }
        });
    for (std::thread& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(results[t], serial) << "thread " << t;
}

TEST(ObjectBvh, FromSceneFindsTheBlockerOfAShadow) {
    // A floor, a slab above it and a sphere off to the side, under a light straight above.
    SceneDescription d;
    d.materials["m"] = MaterialDesc();
    auto add = [&](ShapeDesc shape) {
        ObjectDesc o;
        o.shape = std::move(shape);
        o.material = "m";
        d.objects.push_back(std::move(o));
    };
    add(BoxDesc{{-10, -1, -10}, {10, 0, 10}});
    add(BoxDesc{{-1, 2, -1}, {1, 2.2, 1}});
    add(SphereDesc{{6, 1, 6}, 1.0});
    const Scene scene(d);
    const ObjectBvh bvh(scene);
    ASSERT_EQ(bvh.objectCount(), 3);
    for (int i = 0; i < 3; ++i) {
        const Bounds3 exact = scene.objects()[i].bounds();
        EXPECT_LT(bvh.objectBounds(i).lo.x, exact.lo.x);
        EXPECT_GT(bvh.objectBounds(i).hi.y, exact.hi.y);
        EXPECT_LT(bvh.objectBounds(i).hi.y - exact.hi.y, 1e-6);
    }
    const int floor[] = {0};
    const Vec3 up(0, 1, 0);
    // Hit points on the floor under the slab, and beside it.
    const Bounds3 under({-0.5, 0, -0.5}, {0.5, 0, 0.5});
    const Bounds3 open({3, 0, -3}, {4, 0, -2});
    EXPECT_EQ(bvh.firstBlocker(Shaft::alongDirection(under, up, scene.bounds()), floor), 1);
    EXPECT_EQ(bvh.firstBlocker(Shaft::alongDirection(open, up, scene.bounds()), floor), -1);
    EXPECT_EQ(bvh.firstBlocker(Shaft::towardsPoint(open, {6, 1.5, 10}), floor), 2);
    // Without excluding the floor, the floor's own (padded) box is in every shaft from it.
    EXPECT_EQ(bvh.firstBlocker(Shaft::alongDirection(open, up, scene.bounds()), {}), 0);
}

TEST(ObjectBvh, ACsgObjectBlocksOnlyWhereItsPartsAre) {
    // A dumbbell without a bar (two spheres in one union) over a floor, light above: a
    // shadow shaft through the gap between the spheres meets the union's box, not its
    // parts; one under a sphere meets that part.
    SceneDescription d;
    d.materials["m"] = MaterialDesc();
    ObjectDesc floor;
    floor.shape = BoxDesc{{-10, -1, -10}, {10, 0, 10}};
    floor.material = "m";
    d.objects.push_back(floor);
    ObjectDesc dumbbell;
    dumbbell.shape = CsgDesc{CsgOp::Union};
    dumbbell.material = "m";
    for (double x : {-3.0, 3.0}) {
        ObjectDesc ball;
        ball.shape = SphereDesc{{x, 2, 0}, 1.0};
        dumbbell.children.push_back(ball);
    }
    d.objects.push_back(dumbbell);
    const Scene scene(d);
    const ObjectBvh bvh(scene);
    ASSERT_EQ(bvh.objectCover(0).size(), 1u);
    ASSERT_EQ(bvh.objectCover(1).size(), 2u);
    const int own[] = {0};
    const Vec3 up(0, 1, 0);
    const Bounds3 gap({-0.5, 0, -0.5}, {0.5, 0, 0.5});
    const Bounds3 underBall({2.5, 0, -0.5}, {3.5, 0, 0.5});
    EXPECT_TRUE(Shaft::alongDirection(gap, up, scene.bounds()).mayIntersect(bvh.objectBounds(1)));
    EXPECT_EQ(bvh.firstBlocker(Shaft::alongDirection(gap, up, scene.bounds()), own), -1);
    EXPECT_EQ(bvh.firstBlocker(Shaft::alongDirection(underBall, up, scene.bounds()), own), 1);
    int candidates = 0;
    bvh.forEachCandidate(Shaft::alongDirection(gap, up, scene.bounds()),
                         [&](int object) { candidates += object == 1; });
    EXPECT_EQ(candidates, 0);
}

}  // namespace
}  // namespace irt
