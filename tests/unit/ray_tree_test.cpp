// SPDX-License-Identifier: MIT
//
// Ray trees: interning equal trees gives one pointer and varying any field gives another;
// random trees agree with a structural reference (pointers equal exactly when the trees'
// serialisations are); concurrent interning from several threads, in different orders,
// yields the same canonical pointers and the same table size (also run under TSan);
// pointers stay valid while the table grows; a small table is small; copying into a fresh
// table (compaction) keeps structure and sharing; the builder's inline and heap light storage.
#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "interp/ray_tree.h"

namespace irt {
namespace {

/// A ray tree as a plain value: the reference the table is checked against.
struct TreeDesc {
    int object = RayTree::kMiss;
    int face = -1;
    bool tir = false;
    std::vector<LightStatus> lights;
    std::unique_ptr<TreeDesc> reflected, refracted;
};

std::string serialize(const TreeDesc* t) {
    if (!t)
        return "_";
    // Appended piece by piece (GCC 12 warns falsely on chains of string operator+).
    std::string s = "(";
    s += std::to_string(t->object);
    s += ',';
    s += std::to_string(t->face);
    s += t->tir ? ",T,[" : ",F,[";
    for (const LightStatus& l : t->lights) {
        s += std::to_string(l.code());
        s += ';';
    }
    s += "],";
    s += serialize(t->reflected.get());
    s += ',';
    s += serialize(t->refracted.get());
    s += ')';
    return s;
}

/// Interns bottom up; records every subtree's canonical pointer in seen (if given).
const RayTree* internDesc(RayTreeTable& table, const TreeDesc* t,
                          std::map<std::string, const RayTree*>* seen = nullptr) {
    if (!t)
        return nullptr;
    RayTreeBuilder b(t->object, t->face, static_cast<int>(t->lights.size()));
    for (std::size_t i = 0; i < t->lights.size(); ++i)
        b.setLight(static_cast<int>(i), t->lights[i]);
    b.setTir(t->tir);
    b.setReflected(internDesc(table, t->reflected.get(), seen));
    b.setRefracted(internDesc(table, t->refracted.get(), seen));
    const RayTree* p = b.intern(table);
    if (seen)
        seen->emplace(serialize(t), p);
    return p;
}

/// Random trees over a small alphabet, so that many subtrees coincide.
std::unique_ptr<TreeDesc> randomTree(std::mt19937_64& rng, int depth, int lightCount) {
    auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
    auto t = std::make_unique<TreeDesc>();
    if (pick(8) == 0)
        return t;  // a miss
    t->object = pick(3);
    t->face = pick(2);
    t->tir = pick(6) == 0;
    for (int i = 0; i < lightCount; ++i) {
        const int k = pick(5);
        t->lights.push_back(k < 3    ? LightStatus::lit()
                            : k == 3 ? LightStatus::facingAway()
                                     : LightStatus::blocked());
    }
    if (depth > 0 && pick(3) != 0)
        t->reflected = randomTree(rng, depth - 1, lightCount);
    if (depth > 0 && pick(3) == 0)
        t->refracted = randomTree(rng, depth - 1, lightCount);
    return t;
}

void collectSubtrees(const TreeDesc* t, std::set<std::string>* out) {
    if (!t)
        return;
    out->insert(serialize(t));
    collectSubtrees(t->reflected.get(), out);
    collectSubtrees(t->refracted.get(), out);
}

TEST(LightStatus, Kinds) {
    EXPECT_EQ(LightStatus().kind(), LightStatus::Kind::FacingAway);
    EXPECT_EQ(LightStatus::lit().kind(), LightStatus::Kind::Lit);
    EXPECT_EQ(LightStatus::blocked().kind(), LightStatus::Kind::Blocked);
    EXPECT_NE(LightStatus::blocked(), LightStatus::lit());
    EXPECT_NE(LightStatus::blocked(), LightStatus::facingAway());
    EXPECT_NE(LightStatus::lit(), LightStatus::facingAway());
}

TEST(RayTreeTable, EqualTreesShareOnePointer) {
    RayTreeTable table;
    EXPECT_EQ(table.size(), 1u);  // the background
    EXPECT_TRUE(table.background()->isMiss());
    EXPECT_EQ(table.intern(RayTree()), table.background());

    const LightStatus lightsA[] = {LightStatus::lit(), LightStatus::blocked()};
    std::vector<LightStatus> lightsB(std::begin(lightsA), std::end(lightsA));  // other storage
    RayTree child;
    child.object = 2;
    child.face = 1;
    child.lights = lightsA;
    const RayTree* c1 = table.intern(child);
    child.lights = lightsB;
    const RayTree* c2 = table.intern(child);
    EXPECT_EQ(c1, c2);
    EXPECT_NE(c1->lights.data(), lightsA);  // the table owns a copy
    lightsB[0] = LightStatus::facingAway();
    EXPECT_EQ(c1->lights[0], LightStatus::lit());

    RayTree parent;
    parent.object = 0;
    parent.lights = lightsA;
    parent.reflected = c1;
    parent.refracted = table.background();
    const RayTree* p1 = table.intern(parent);
    parent.reflected = c2;
    EXPECT_EQ(table.intern(parent), p1);
    EXPECT_EQ(table.size(), 3u);
    EXPECT_EQ(p1->reflected, c1);
    EXPECT_EQ(p1->refracted, table.background());
    EXPECT_GT(table.bytes(), 0u);
}

TEST(RayTreeTable, EveryFieldDistinguishes) {
    RayTreeTable table;
    const LightStatus two[] = {LightStatus::lit(), LightStatus::lit()};
    RayTree base;
    base.object = 1;
    base.face = 0;
    base.lights = two;
    RayTree leaf;
    leaf.object = 4;
    leaf.lights = two;
    const RayTree* leafP = table.intern(leaf);

    std::vector<RayTree> variants(13, base);
    variants[1].object = 2;
    variants[2].face = 1;
    variants[3].tir = true;
    const LightStatus lit1[] = {LightStatus::lit()};
    variants[4].lights = lit1;  // fewer lights
    const LightStatus away[] = {LightStatus::lit(), LightStatus::facingAway()};
    variants[5].lights = away;
    const LightStatus blocked1[] = {LightStatus::lit(), LightStatus::blocked()};
    variants[6].lights = blocked1;
    const LightStatus blocked2[] = {LightStatus::blocked(), LightStatus::blocked()};
    variants[7].lights = blocked2;  // both blocked
    const LightStatus swapped[] = {LightStatus::blocked(), LightStatus::lit()};
    variants[8].lights = swapped;  // the same statuses on other lights
    variants[9].reflected = table.background();
    variants[10].refracted = table.background();
    variants[11].reflected = leafP;
    variants[12].refracted = leafP;

    std::set<const RayTree*> pointers;
    for (const RayTree& v : variants) pointers.insert(table.intern(v));
    EXPECT_EQ(pointers.size(), variants.size());
    EXPECT_FALSE(pointers.contains(table.background()));
    EXPECT_FALSE(pointers.contains(leafP));
    // Interning them all again adds nothing.
    const std::size_t before = table.size();
    for (const RayTree& v : variants) EXPECT_TRUE(pointers.contains(table.intern(v)));
    EXPECT_EQ(table.size(), before);
}

TEST(RayTreeTable, RandomTreesMatchTheStructuralReference) {
    std::mt19937_64 rng(11);
    RayTreeTable table;
    std::map<std::string, const RayTree*> seen;
    std::set<std::string> distinct;
    for (int i = 0; i < 5000; ++i) {
        const auto t = randomTree(rng, 4, 3);
        std::map<std::string, const RayTree*> local;
        const RayTree* p = internDesc(table, t.get(), &local);
        ASSERT_EQ(local.at(serialize(t.get())), p);
        for (const auto& [key, ptr] : local) {
            const auto [it, inserted] = seen.emplace(key, ptr);
            ASSERT_EQ(it->second, ptr) << key;  // equal trees, equal pointers, always
        }
        collectSubtrees(t.get(), &distinct);
    }
    // Different trees, different pointers: as many nodes as distinct subtrees (+ background,
    // which a random miss also is).
    std::set<const RayTree*> pointers;
    for (const auto& [key, ptr] : seen) pointers.insert(ptr);
    EXPECT_EQ(pointers.size(), seen.size());
    const TreeDesc miss;
    distinct.insert(serialize(&miss));
    EXPECT_EQ(table.size(), distinct.size());
    EXPECT_GT(distinct.size(), 1000u);  // the test does exercise many distinct trees
}

TEST(RayTreeTable, ConcurrentInterningIsConsistent) {
    constexpr int kTrees = 3001;  // prime, so every stride below visits every tree
    constexpr int kThreads = 4;
    std::mt19937_64 rng(123);
    std::vector<std::unique_ptr<TreeDesc>> trees;
    const TreeDesc miss;
    std::set<std::string> distinct = {serialize(&miss)};  // the background
    for (int i = 0; i < kTrees; ++i) {
        trees.push_back(randomTree(rng, 5, 2));
        collectSubtrees(trees.back().get(), &distinct);
    }
    RayTreeTable table;
    std::vector<std::vector<const RayTree*>> roots(kThreads, std::vector<const RayTree*>(kTrees));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            // Overlapping work in different orders: forwards, backwards, strided.
            for (int k = 0; k < kTrees; ++k) {
                const int i = t == 1 ? kTrees - 1 - k : (k * (2 * t + 1)) % kTrees;
                roots[t][i] = internDesc(table, trees[i].get());
            }
        });
    for (std::thread& th : threads) th.join();
    for (int t = 1; t < kThreads; ++t) EXPECT_EQ(roots[t], roots[0]) << "thread " << t;
    EXPECT_EQ(table.size(), distinct.size());
    // And the same answers from a serial table, up to the pointers themselves.
    RayTreeTable serial;
    for (int i = 0; i < kTrees; ++i) internDesc(serial, trees[i].get());
    EXPECT_EQ(serial.size(), table.size());
    // Roots are equal exactly when their trees are.
    for (int i = 0; i < 200; ++i)
        for (int j = 0; j < 200; ++j)
            ASSERT_EQ(roots[0][i] == roots[0][j],
                      serialize(trees[i].get()) == serialize(trees[j].get()));
}

TEST(RayTreeTable, PointersStayValidAsTheTableGrows) {
    RayTreeTable table;
    std::vector<const RayTree*> nodes;
    std::vector<LightStatus> lights(3, LightStatus::lit());
    for (int i = 0; i < 100000; ++i) {
        RayTree n;
        n.object = i;
        n.face = i % 3;
        lights[1] = i % 2 ? LightStatus::blocked() : LightStatus::facingAway();
        n.lights = lights;
        nodes.push_back(table.intern(n));
    }
    EXPECT_EQ(table.size(), 100001u);
    for (int i = 0; i < 100000; ++i) {
        ASSERT_EQ(nodes[i]->object, i);
        ASSERT_EQ(nodes[i]->face, i % 3);
        ASSERT_EQ(nodes[i]->lights.size(), 3u);
        ASSERT_EQ(nodes[i]->lights[1], i % 2 ? LightStatus::blocked() : LightStatus::facingAway());
    }
    // 100000 nodes of 56 + 12 bytes, plus the sets.
    EXPECT_GT(table.bytes(), 100000u * (sizeof(RayTree) + 12));
    EXPECT_LT(table.bytes(), 100000u * (sizeof(RayTree) + 12) * 4);
}

TEST(RayTreeTable, ASmallTableIsSmall) {
    // Chunks start small: a table of a few trees holds kilobytes, not 64 shards' chunks.
    RayTreeTable table;
    std::vector<LightStatus> lights(2, LightStatus::lit());
    for (int i = 0; i < 64; ++i) {
        RayTree n;
        n.object = i;
        n.lights = lights;
        table.intern(n);
    }
    EXPECT_LT(table.bytes(), 256u * 1024);
}

TEST(RayTreeCopier, CopiesKeepStructureAndSharing) {
    // Trees copied into a fresh table equal their originals' serialisations, equal subtrees
    // share one pointer there too, the background maps to the new background, and only
    // what was copied is stored (compaction drops the rest).
    std::mt19937_64 rng(7);
    RayTreeTable from;
    std::vector<std::unique_ptr<TreeDesc>> descs;
    std::vector<const RayTree*> trees;
    for (int i = 0; i < 400; ++i) {
        descs.push_back(randomTree(rng, 3, 2));
        trees.push_back(internDesc(from, descs.back().get()));
    }
    trees.push_back(from.background());
    RayTreeTable into;
    RayTreeCopier copy(into);
    std::map<const RayTree*, const RayTree*> copies;
    std::set<std::string> kept;
    for (std::size_t i = 0; i < trees.size(); i += 2) {  // every other tree survives
        copies[trees[i]] = copy(trees[i]);
        if (i < descs.size())
            collectSubtrees(descs[i].get(), &kept);
    }
    EXPECT_EQ(copy(nullptr), nullptr);
    EXPECT_EQ(copy(from.background()), into.background());
    // Stored: every subtree of a kept tree, and the background, which a fresh table holds.
    const TreeDesc miss;
    kept.insert(serialize(&miss));
    EXPECT_EQ(into.size(), kept.size());
    EXPECT_LT(into.size(), from.size());
    std::function<void(const RayTree*, const RayTree*)> same = [&](const RayTree* a,
                                                                   const RayTree* b) {
        ASSERT_EQ(a == nullptr, b == nullptr);
        if (!a)
            return;
        EXPECT_NE(a, b);
        EXPECT_EQ(a->object, b->object);
        EXPECT_EQ(a->face, b->face);
        EXPECT_EQ(a->tir, b->tir);
        EXPECT_EQ(a->hash, b->hash);
        EXPECT_TRUE(
            std::equal(a->lights.begin(), a->lights.end(), b->lights.begin(), b->lights.end()));
        same(a->reflected, b->reflected);
        same(a->refracted, b->refracted);
    };
    for (const auto& [original, copied] : copies) same(original, copied);
    // Interning in the new table finds the copies: a copied tree is canonical there.
    for (std::size_t i = 0; i < descs.size(); i += 2)
        EXPECT_EQ(internDesc(into, descs[i].get()), copies[trees[i]]);
}

TEST(RayTreeBuilder, InlineAndHeapLights) {
    RayTreeTable table;
    for (int count :
         {0, 1, RayTreeBuilder::kInlineLights, RayTreeBuilder::kInlineLights + 1, 100}) {
        RayTreeBuilder b(5, 2, count);
        ASSERT_EQ(b.node().lights.size(), static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) {
            EXPECT_EQ(b.node().lights[i], LightStatus::facingAway());  // the default
            b.setLight(i, i % 2 ? LightStatus::blocked() : LightStatus::lit());
        }
        b.setTir(true);
        b.setReflected(table.background());
        const RayTree* p = b.intern(table);
        ASSERT_EQ(p->lights.size(), static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i)
            EXPECT_EQ(p->lights[i], i % 2 ? LightStatus::blocked() : LightStatus::lit());
        EXPECT_TRUE(p->tir);
        EXPECT_EQ(p->reflected, table.background());
        EXPECT_EQ(p->refracted, nullptr);
        EXPECT_EQ(b.intern(table), p);
    }
}

}  // namespace
}  // namespace irt
