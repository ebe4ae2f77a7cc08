// SPDX-License-Identifier: MIT
//
// The unique-ray memo, LatticeCache (SPEC 6): each key computed once, also under
// contention, a throwing compute retried, and over a linetree split each distinct ray once.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "linetree/lattice_cache.h"
#include "linetree/linetree.h"
#include "linetree_test_util.h"

namespace irt {
namespace {

using testing::bits;
using testing::Cell;
using testing::testPair;
using testing::Tree;

TEST(LatticeCache, ComputesOnceAndCounts) {
    LatticeCache<double> cache;
    int calls = 0;
    const double& a = cache.getOrCompute({1, 2, 3, 4}, [&] { return ++calls * 1.5; });
    const double& b = cache.getOrCompute({1, 2, 3, 4}, [&] { return ++calls * 1.5; });
    EXPECT_EQ(&a, &b);
    EXPECT_EQ(a, 1.5);
    EXPECT_EQ(calls, 1);
    EXPECT_EQ(cache.getOrCompute({4, 3, 2, 1}, [&] { return ++calls * 1.5; }), 3.0);
    EXPECT_EQ(cache.size(), 2u);
    EXPECT_EQ(cache.hits(), 1u);
    EXPECT_EQ(cache.misses(), 2u);
    EXPECT_EQ(cache.find({1, 2, 3, 4}), &a);
    EXPECT_EQ(cache.find({0, 0, 0, 0}), nullptr);
    // References stay valid as the map grows.
    std::size_t small = cache.bytes();
    for (std::uint32_t i = 0; i < 20000; ++i)
        cache.getOrCompute({i, i + 1, 7, 1u << 20}, [&] { return double(i); });
    EXPECT_EQ(&cache.getOrCompute({1, 2, 3, 4}, [] { return -1.0; }), &a);
    EXPECT_EQ(a, 1.5);
    EXPECT_EQ(cache.getOrCompute({123, 124, 7, 1u << 20}, [] { return -1.0; }), 123.0);
    EXPECT_GT(cache.bytes(), small);
    cache.clear();
    EXPECT_EQ(cache.size(), 0u);
}

TEST(LatticeCache, ThrowingComputeIsRetried) {
    LatticeCache<int> cache;
    EXPECT_THROW(cache.getOrCompute({0, 0, 0, 1}, []() -> int { throw std::runtime_error("x"); }),
                 std::runtime_error);
    EXPECT_EQ(cache.find({0, 0, 0, 1}), nullptr);
    EXPECT_EQ(cache.getOrCompute({0, 0, 0, 1}, [] { return 5; }), 5);
    EXPECT_EQ(cache.misses(), 1u);
}

TEST(LatticeCache, ThrowingComputeUnderContentionIsRetriedOnce) {
    constexpr int kThreads = 4;
    LatticeCache<int> cache;
    std::atomic<int> calls{0}, thrown{0}, ready{0};
    std::vector<int> values(kThreads, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            ready.fetch_add(1);
            while (ready.load() < kThreads) {
            }
            try {
                values[t] = cache.getOrCompute({9, 9, 9, 9}, [&] {
                    if (calls.fetch_add(1) == 0) {
                        std::this_thread::sleep_for(std::chrono::milliseconds(20));
                        throw std::runtime_error("first compute fails");
                    }
                    return 42;
                });
            } catch (const std::runtime_error&) {
                thrown.fetch_add(1);
            }
        });
    for (std::thread& th : threads) th.join();
    // The failed compute's caller sees the exception; exactly one other computes.
    EXPECT_EQ(calls.load(), 2);
    EXPECT_EQ(thrown.load(), 1);
    EXPECT_EQ(std::count(values.begin(), values.end(), 42), kThreads - 1);
    EXPECT_EQ(cache.misses(), 1u);
    EXPECT_EQ(cache.hits(), std::size_t(kThreads - 2));
}

TEST(LatticeCache, ComputeOncePerKeyUnderContention) {
    constexpr int kThreads = 6, kKeys = 2000;
    LatticeCache<std::vector<double>> cache;
    std::vector<std::atomic<int>> calls(kKeys);
    std::vector<std::vector<const std::vector<double>*>> got(
        kThreads, std::vector<const std::vector<double>*>(kKeys));
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            std::vector<int> order(kKeys);
            for (int i = 0; i < kKeys; ++i) order[i] = i;
            std::shuffle(order.begin(), order.end(), std::mt19937(t));
            // Half the threads start with the same keys, to collide on them.
            if (t % 2)
                std::sort(order.begin(), order.end());
            ready.fetch_add(1);
            while (ready.load() < kThreads) {
            }
            for (int i : order) {
                const LatticeKey key{std::uint32_t(i), std::uint32_t(i % 7), 3, 1u << 20};
                got[t][i] = &cache.getOrCompute(key, [&, i] {
                    calls[i].fetch_add(1);
                    // Take a while, so that other threads arrive during the compute.
                    volatile double sink = 0;
                    for (int s = 0; s < 200; ++s) sink = sink + s;
                    return std::vector<double>{double(i), double(i) * 0.5};
                });
            }
        });
    for (std::thread& th : threads) th.join();
    for (int i = 0; i < kKeys; ++i) {
        EXPECT_EQ(calls[i].load(), 1) << "key " << i;
        for (int t = 1; t < kThreads; ++t) EXPECT_EQ(got[t][i], got[0][i]);
        EXPECT_EQ((*got[0][i])[0], double(i));
    }
    EXPECT_EQ(cache.size(), std::size_t(kKeys));
    EXPECT_EQ(cache.misses(), std::size_t(kKeys));
    EXPECT_EQ(cache.hits() + cache.misses(), std::size_t(kThreads * kKeys));
}

TEST(LatticeCache, MemoOverASplitTracesEachDistinctRayOnce) {
    // Interpolants for a cell and its 16 children need 16 + 256 extremal rays, of which
    // 81 are distinct; the next level of four-way splits adds 20 per child.
    Tree tree(testPair());
    LatticeCache<RayCoords> memo;
    int traced = 0;
    auto sample = [&](const Cell& c) {
        for (int k = 0; k < 16; ++k) {
            const LatticeKey key = c.latticeCorner(k);
            const RayCoords& x = memo.getOrCompute(key, [&] {
                ++traced;
                return tree.toWorld(key);
            });
            const RayCoords corner = c.corner(k);
            for (int i = 0; i < 4; ++i) EXPECT_EQ(bits(x[i]), bits(corner[i]));
        }
    };
    sample(tree.root());
    tree.ensureChildren(tree.root(), Split::All16);
    for (int j = 0; j < 16; ++j) sample(*tree.root().child(j));
    EXPECT_EQ(traced, 81);
    EXPECT_EQ(memo.hits(), 272u - 81u);
    Cell& c = *tree.root().child(9);
    tree.ensureChildren(c, Split::BD);
    for (int j = 0; j < 4; ++j) sample(*c.child(j));
    EXPECT_EQ(traced, 81 + 20);
}

}  // namespace
}  // namespace irt
