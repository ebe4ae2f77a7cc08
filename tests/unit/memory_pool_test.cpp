// SPDX-License-Identifier: MIT
// The block pools of the linetree cache (SPEC 7): bytes reported are exactly the slabs
// allocated and the slots in use, freed slots are reused before a new slab, allocation is
// thread-safe; a pooled linetree returns its blocks and payloads, eviction included; a
// pooled unique-ray memo frees its nodes when entries are evicted by age, and gives back
// the bucket arrays that eviction leaves sparse.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "linetree/lattice_cache.h"
#include "linetree/linetree.h"
#include "memory/block_pool.h"
#include "memory/node_arena.h"
#include "util/allocator.h"

namespace irt {
namespace {

TEST(BlockPool, AccountsSlabsAndSlotsExactly) {
    BlockPool pool(100, 8, 1000);  // slots of 104 bytes in slabs of 1024: 9 to a slab
    EXPECT_EQ(pool.slotBytes(), 104u);
    EXPECT_EQ(pool.slotsPerSlab(), 9u);
    EXPECT_EQ(pool.reservedBytes(), 0u);
    std::vector<void*> slots;
    for (int i = 0; i < 10; ++i) slots.push_back(pool.allocate());
    const std::size_t slab = 1024;
    EXPECT_EQ(pool.reservedBytes(), 2 * slab);
    EXPECT_EQ(pool.liveBytes(), 10 * 104u);
    EXPECT_EQ(pool.freeBytes(), 2 * slab - 10 * 104u);
    EXPECT_EQ(std::set<void*>(slots.begin(), slots.end()).size(), 10u);
    for (void* p : slots) EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 8, 0u);
    std::size_t live = 0;
    for (std::size_t i = 0; i < pool.slotCapacity(); ++i) live += pool.liveSlot(i) ? 1 : 0;
    EXPECT_EQ(live, 10u);
    // Freed slots are reused: no third slab.
    for (int i = 0; i < 5; ++i) pool.deallocate(slots[i]);
    EXPECT_EQ(pool.liveBytes(), 5 * 104u);
    for (int i = 0; i < 5; ++i) slots[i] = pool.allocate();
    EXPECT_EQ(pool.reservedBytes(), 2 * slab);
    EXPECT_THROW(pool.deallocate(reinterpret_cast<std::byte*>(slots[0]) + 1), Error);
    for (void* p : slots) pool.deallocate(p);
    EXPECT_EQ(pool.liveBytes(), 0u);
    EXPECT_THROW(pool.deallocate(slots[0]), Error);  // freed twice
}

TEST(BlockPool, OnceItHoldsAHugePageItGrowsByWholeHugePageRegions) {
    // Slots of 4 KiB in slabs of 256 KiB: 64 to a slab, 8 slabs to a huge page.
    const std::size_t slab = std::size_t(256) << 10;
    BlockPool pool(4096, 64, slab);
    ASSERT_EQ(pool.slotsPerSlab(), 64u);
    const std::size_t perRegion = kHugePageBytes / slab;
    std::vector<void*> slots;
    auto fillSlabs = [&](std::size_t n) {
        for (std::size_t i = 0; i < n * pool.slotsPerSlab(); ++i) slots.push_back(pool.allocate());
    };
    fillSlabs(perRegion);  // single slabs up to a huge page's worth
    EXPECT_EQ(pool.reservedBytes(), kHugePageBytes);
    fillSlabs(1);  // the next slab opens a region, reserved whole
    EXPECT_EQ(pool.reservedBytes(), 2 * kHugePageBytes);
    EXPECT_EQ(pool.slotCapacity(), (perRegion + 1) * pool.slotsPerSlab());
    const auto regionStart = reinterpret_cast<std::uintptr_t>(slots[perRegion * 64]);
    EXPECT_EQ(regionStart % kHugePageBytes, 0u);
    fillSlabs(perRegion - 1);  // the rest of the region: nothing more reserved
    EXPECT_EQ(pool.reservedBytes(), 2 * kHugePageBytes);
    for (std::size_t i = perRegion * 64; i < slots.size(); ++i) {
        const auto a = reinterpret_cast<std::uintptr_t>(slots[i]);
        EXPECT_TRUE(a >= regionStart && a + 4096 <= regionStart + kHugePageBytes) << i;
    }
    fillSlabs(1);  // a second region
    EXPECT_EQ(pool.reservedBytes(), 3 * kHugePageBytes);
    EXPECT_EQ(std::set<void*>(slots.begin(), slots.end()).size(), slots.size());
    EXPECT_EQ(pool.liveBytes(), slots.size() * 4096);
    // Slots of regions are freed, found and reused like any other.
    std::size_t live = 0;
    for (std::size_t i = 0; i < pool.slotCapacity(); ++i) live += pool.liveSlot(i) ? 1 : 0;
    EXPECT_EQ(live, slots.size());
    pool.deallocate(slots.back());
    EXPECT_THROW(pool.deallocate(slots.back()), Error);  // freed twice
    EXPECT_EQ(pool.allocate(), slots.back());
    for (void* p : slots) pool.deallocate(p);
    EXPECT_EQ(pool.liveBytes(), 0u);
    EXPECT_EQ(pool.reservedBytes(), 3 * kHugePageBytes);  // kept until the pool dies
}

TEST(BlockPool, ConcurrentAllocationHandsOutDistinctSlots) {
    BlockPool pool(64, 64, 4096);
    constexpr int kThreads = 4, kEach = 2000;
    std::vector<std::vector<void*>> got(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            for (int i = 0; i < kEach; ++i) {
                got[t].push_back(pool.allocate());
                if (i % 3 == 0) {
                    pool.deallocate(got[t].back());
                    got[t].pop_back();
                }
            }
        });
    for (auto& th : threads) th.join();
    std::set<void*> all;
    for (auto& v : got) all.insert(v.begin(), v.end());
    std::size_t n = 0;
    for (auto& v : got) n += v.size();
    EXPECT_EQ(all.size(), n);
    EXPECT_EQ(pool.liveBytes(), n * 64);
}

struct Counted {
    static inline int alive = 0;
    Counted() { ++alive; }
    ~Counted() { --alive; }
};

TEST(PooledLinetree, BlocksComeFromThePoolsAndEvictionReturnsThem) {
    using Tree = Linetree<Counted>;
    BlockPool p16(16 * sizeof(Tree::Cell), alignof(Tree::Cell));
    BlockPool p4(4 * sizeof(Tree::Cell), alignof(Tree::Cell));
    FacePair fp;
    fp.lo = {0, 0, 0, 0};
    fp.hi = {1, 1, 1, 1};
    {
        Tree tree(fp, LinetreeBlocks{&p16, &p4});
        Tree::Cell& root = tree.root();
        tree.ensureChildren(root, Split::All16);
        Tree::Cell& c = *root.child(3);
        tree.ensureChildren(c, Split::AC);
        c.child(1)->offerPayload(std::make_unique<Counted>());
        root.child(0)->offerPayload(std::make_unique<Counted>());
        EXPECT_EQ(p16.liveBytes(), 16 * sizeof(Tree::Cell));
        EXPECT_EQ(p4.liveBytes(), 4 * sizeof(Tree::Cell));
        EXPECT_EQ(tree.cellCount(), 21u);
        EXPECT_EQ(Counted::alive, 2);
        EXPECT_THROW(tree.evictChildren(root), Error);  // child 3 has children
        c.touch(5);
        EXPECT_EQ(c.lastTouched(), 5u);
        const auto lo1 = c.child(1)->latticeLo(), hi1 = c.child(1)->latticeHi();
        EXPECT_EQ(tree.evictChildren(c), 4u);
        EXPECT_TRUE(c.isLeaf());
        EXPECT_EQ(p4.liveBytes(), 0u);
        EXPECT_EQ(Counted::alive, 1);
        EXPECT_EQ(tree.cellCount(), 17u);
        EXPECT_TRUE(tree.evictPayload(*root.child(0)));
        EXPECT_FALSE(tree.evictPayload(*root.child(0)));
        EXPECT_EQ(Counted::alive, 0);
        EXPECT_EQ(tree.payloadCount(), 0u);
        // Rebuilt children are the same cells again.
        tree.ensureChildren(c, Split::AC);
        EXPECT_EQ(c.child(1)->latticeLo(), lo1);
        EXPECT_EQ(c.child(1)->latticeHi(), hi1);
        EXPECT_EQ(p4.liveBytes(), 4 * sizeof(Tree::Cell));
        root.child(7)->offerPayload(std::make_unique<Counted>());
    }
    // The tree's destructor returns everything.
    EXPECT_EQ(p16.liveBytes(), 0u);
    EXPECT_EQ(p4.liveBytes(), 0u);
    EXPECT_EQ(Counted::alive, 0);
}

TEST(PooledLatticeCache, NodesAreAccountedAndEvictedByAge) {
    NodeArena arena;
    {
        LatticeCache<std::vector<int>> cache(&arena);
        for (std::uint32_t k = 0; k < 100; ++k)
            cache.getOrCompute(
                {k, 0, 0, 0}, [&] { return std::vector<int>(3, int(k)); }, k < 50 ? 1 : 2);
        EXPECT_EQ(cache.size(), 100u);
        const std::size_t live = arena.liveNodeBytes();
        EXPECT_GT(live, 0u);
        EXPECT_EQ(live % 100, 0u);  // one node per key, all of one size
        EXPECT_GE(arena.reservedNodeBytes(), live);
        // Keys asked for again in frame 3 survive an eviction of everything before 3.
        for (std::uint32_t k = 0; k < 10; ++k) EXPECT_NE(cache.find({k, 0, 0, 0}, 3), nullptr);
        int evicted = 0;
        EXPECT_EQ(cache.evictUnusedSince(3,
                                         [&](const std::vector<int>& v) {
                                             EXPECT_EQ(v.size(), 3u);
                                             ++evicted;
                                         }),
                  90u);
        EXPECT_EQ(evicted, 90);
        EXPECT_EQ(cache.size(), 10u);
        EXPECT_EQ(arena.liveNodeBytes(), live / 10);
        EXPECT_EQ(cache.find({50, 0, 0, 0}), nullptr);
        EXPECT_NE(cache.find({9, 0, 0, 0}), nullptr);
    }
    EXPECT_EQ(arena.liveNodeBytes(), 0u);
    EXPECT_EQ(arena.arrayBytes(), 0u);
}

TEST(PooledLatticeCache, EvictionGivesBackBucketArrays) {
    // The map never shrinks by itself: without a rebuild, its buckets would keep evicted
    // entries' memory alive (SPEC 7: hash tables must not).
    NodeArena arena;
    LatticeCache<int> cache(&arena);
    for (std::uint32_t k = 0; k < 20000; ++k)
        cache.getOrCompute(
            {k, 1, 2, 3}, [&] { return int(k); }, k < 100 ? 2 : 1);
    const std::size_t full = arena.arrayBytes();
    EXPECT_GT(full, 20000u * sizeof(void*));
    EXPECT_EQ(cache.evictUnusedSince(2, [](int) {}), 19900u);
    EXPECT_LT(arena.arrayBytes(), full / 8);
    // The survivors moved with the rebuild: found, with their values and stamps.
    for (std::uint32_t k = 0; k < 100; ++k) {
        const int* v = cache.find({k, 1, 2, 3});
        ASSERT_NE(v, nullptr);
        EXPECT_EQ(*v, int(k));
    }
    EXPECT_EQ(cache.evictUnusedSince(2, [](int) {}), 0u);
    int computed = 0;
    EXPECT_EQ(cache.getOrCompute({5, 1, 2, 3}, [&] { return ++computed; }), 5);
    EXPECT_EQ(computed, 0);
    // Emptied, the map holds no array at all.
    EXPECT_EQ(cache.evictUnusedSince(3, [](int) {}), 100u);
    EXPECT_EQ(arena.arrayBytes(), 0u);
}

TEST(Allocator, KeepFreedFrameMemoryTakesFrameSizedBlocksFromTheHeap) {
    // A frame's per-pixel arrays (26 MB at 1200x900) must come from the heap and stay there
    // when freed; glibc's defaults mmap each and fault its pages in again every frame. The
    // setting once compiled to nothing (its #if looked for __GLIBC__ before any header had
    // defined it), so check its effect: a 31 MiB block, above anything glibc's own
    // threshold reaches unless a freed mmapped block that large raised it, is not mmapped.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    keepFreedFrameMemory();  // for the rest of this process too, as in irt and irt-studio
    void* p = std::malloc(std::size_t(31) << 20);
    ASSERT_NE(p, nullptr);
    // glibc keeps a chunk's size, with its IS_MMAPPED bit (2), in the word before it.
    std::size_t size = 0;
    const auto header = reinterpret_cast<std::uintptr_t>(p) - sizeof(std::size_t);
    std::memcpy(&size, reinterpret_cast<const void*>(header), sizeof size);
    const bool mmapped = (size & 2) != 0;
    std::free(p);
    EXPECT_FALSE(mmapped);
#else
    GTEST_SKIP() << "glibc's chunk header is checked only without a sanitizer's allocator";
#endif
}

}  // namespace
}  // namespace irt
