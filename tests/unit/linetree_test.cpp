// SPDX-License-Identifier: MIT
//
// The 4D linetree (SPEC 2, 6): lookups after random subdivision of all three split kinds,
// leaves tiling the root, corners shared bitwise through the lattice and the exact sharing
// counts of SPEC 6, the payload slot, and concurrent walking, subdivision and payload
// installation (also run under ThreadSanitizer).
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "linetree/face_pair.h"
#include "linetree/lattice_cache.h"
#include "linetree/linetree.h"
#include "linetree_test_util.h"
#include "util/error.h"

namespace irt {
namespace {

using testing::bits;
using testing::Cell;
using testing::Tag;
using testing::testPair;
using testing::Tree;

/// A deterministic function of a cell (what a real payload is).
std::uint64_t cellId(const Cell& c) {
    std::uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < 4; ++i) h = (h ^ c.latticeLo()[i]) * 1099511628211ull ^ c.latticeHi()[i];
    return h;
}

/// The half-open box test: a point lies in exactly one leaf.
bool inHalfOpen(const Cell& c, const RayCoords& x) {
    for (int i = 0; i < 4; ++i) {
        const bool top = c.latticeHi()[i] == Tree::kLatticeSize;
        if (!(x[i] >= c.worldLo(i) && (x[i] < c.worldHi(i) || (top && x[i] == c.worldHi(i)))))
            return false;
    }
    return true;
}

RayCoords randomPoint(std::mt19937_64& gen, const Tree& tree) {
    const FacePair& fp = tree.facePair();
    RayCoords x;
    for (int i = 0; i < 4; ++i) {
        switch (std::uniform_int_distribution<int>(0, 3)(gen)) {
            case 0:  // exactly on a lattice value: on cell boundaries
                x[i] = tree.toWorld(
                    i, std::uniform_int_distribution<std::uint32_t>(0, Tree::kLatticeSize)(gen));
                break;
            case 1:  // a coarse lattice value
                x[i] =
                    tree.toWorld(i, std::uniform_int_distribution<std::uint32_t>(0, 8)(gen) << 17);
                break;
            default:
                x[i] = std::uniform_real_distribution<double>(fp.lo[i], fp.hi[i])(gen);
        }
    }
    return x;
}

Split randomSplit(std::mt19937_64& gen, const Cell& c) {
    static constexpr Split kinds[3] = {Split::All16, Split::AC, Split::BD};
    for (int tries = 0; tries < 8; ++tries) {
        Split s = kinds[std::uniform_int_distribution<int>(0, 2)(gen)];
        if (c.canSplit(s))
            return s;
    }
    return Split::None;
}

TEST(Linetree, RootIsTheFacePair) {
    const FacePair fp = testPair();
    Tree tree(fp);
    const Cell& root = tree.root();
    EXPECT_TRUE(root.isLeaf());
    EXPECT_EQ(root.split(), Split::None);
    EXPECT_EQ(root.parent(), nullptr);
    EXPECT_EQ(root.depth(), 0);
    EXPECT_EQ(tree.cellCount(), 1u);
    for (int k = 0; k < 16; ++k) {
        const RayCoords c = root.corner(k);
        for (int i = 0; i < 4; ++i) {
            EXPECT_EQ(bits(c[i]), bits((k >> i) & 1 ? fp.hi[i] : fp.lo[i]));
            EXPECT_EQ(root.latticeCorner(k)[i], (k >> i) & 1 ? Tree::kLatticeSize : 0u);
        }
    }
    RayCoords mid;
    for (int i = 0; i < 4; ++i) mid[i] = 0.5 * (fp.lo[i] + fp.hi[i]);
    EXPECT_EQ(tree.findLeaf(mid), &root);
    EXPECT_EQ(tree.findLeaf(root.corner(15)), &root);
    RayCoords out = mid;
    out[2] = std::nextafter(fp.hi[2], 1e300);
    EXPECT_EQ(tree.findLeaf(out), nullptr);
    out[2] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(tree.findLeaf(out), nullptr);
    // The lattice formula is monotone and exact at both ends.
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(tree.toWorld(i, 0), fp.lo[i]);
        EXPECT_EQ(tree.toWorld(i, Tree::kLatticeSize), fp.hi[i]);
        EXPECT_LE(tree.toWorld(i, Tree::kLatticeSize - 1), fp.hi[i]);
    }
    FacePair bad = fp;
    bad.hi[1] = bad.lo[1];
    EXPECT_THROW(Tree{bad}, Error);
}

TEST(Linetree, FindLeafAfterRandomSubdivision) {
    std::mt19937_64 gen(11);
    for (int round = 0; round < 6; ++round) {
        Tree tree(testPair());
        std::size_t lastBytes = tree.bytes();
        for (int step = 0; step < 150; ++step) {
            Cell* leaf = tree.findLeaf(randomPoint(gen, tree));
            ASSERT_NE(leaf, nullptr);
            const Split s = randomSplit(gen, *leaf);
            if (s == Split::None)
                continue;
            EXPECT_EQ(&tree.ensureChildren(*leaf, s), leaf);
            EXPECT_EQ(leaf->split(), s);
            EXPECT_GT(tree.bytes(), lastBytes);
            lastBytes = tree.bytes();
        }
        std::vector<const Cell*> leaves;
        std::size_t cells = 0;
        tree.forEachLeaf([&](const Cell& c) { leaves.push_back(&c); });
        tree.forEachCell([&](const Cell&) { ++cells; });
        EXPECT_EQ(cells, tree.cellCount());
        // Leaves tile the root: their lattice volumes sum to the root's ...
        long double volume = 0;
        for (const Cell* c : leaves) {
            long double v = 1;
            for (int i = 0; i < 4; ++i)
                v *= (c->latticeHi()[i] - c->latticeLo()[i]) /
                     static_cast<long double>(Tree::kLatticeSize);
            volume += v;
        }
        EXPECT_EQ(volume, 1.0L);
        // ... and every point is in exactly one of them, the one findLeaf returns.
        for (int trial = 0; trial < 3000; ++trial) {
            const RayCoords x = randomPoint(gen, tree);
            const Cell* leaf = tree.findLeaf(x);
            ASSERT_NE(leaf, nullptr);
            ASSERT_TRUE(leaf->isLeaf());
            ASSERT_TRUE(leaf->contains(x));
            int holders = 0;
            for (const Cell* c : leaves)
                if (inHalfOpen(*c, x)) {
                    ++holders;
                    ASSERT_EQ(c, leaf);
                }
            ASSERT_EQ(holders, 1) << "trial " << trial;
            // The path down visits only cells that contain x.
            for (const Cell* c = leaf; c; c = c->parent()) ASSERT_TRUE(c->contains(x));
        }
    }
}

/// Checks the children of `parent` against it, bitwise, through the lattice.
void expectChildrenOnParentLattice(const Tree& tree, const Cell& parent) {
    const Split s = parent.split();
    const unsigned mask = splitAxisMask(s);
    const RayCoords centre = parent.centre();
    ASSERT_EQ(parent.childCount(), splitChildCount(s));
    for (int j = 0; j < parent.childCount(); ++j) {
        const Cell& child = *parent.child(j);
        EXPECT_EQ(child.parent(), &parent);
        EXPECT_EQ(child.depth(), parent.depth() + 1);
        EXPECT_EQ(child.createdBy(), s);
        for (int i = 0; i < 4; ++i) {
            // Which half of axis i the child has (bit b of j for the b-th split axis).
            int upper = -1;
            for (int b = 0; b < (s == Split::All16 ? 4 : 2); ++b)
                if (splitChildAxis(s, b) == i)
                    upper = (j >> b) & 1;
            ASSERT_EQ(upper >= 0, bool((mask >> i) & 1));
            const double lo = upper == 1 ? centre[i] : parent.worldLo(i);
            const double hi = upper == 0 ? centre[i] : parent.worldHi(i);
            for (int k = 0; k < 16; ++k)
                EXPECT_EQ(bits(child.corner(k)[i]), bits((k >> i) & 1 ? hi : lo));
            EXPECT_EQ(bits(child.worldLo(i)), bits(lo));
            EXPECT_EQ(bits(child.worldHi(i)), bits(hi));
        }
        for (int k = 0; k < 16; ++k) {
            const RayCoords c = child.corner(k), viaKey = tree.toWorld(child.latticeCorner(k));
            for (int i = 0; i < 4; ++i) EXPECT_EQ(bits(c[i]), bits(viaKey[i]));
        }
    }
    // Each parent corner is bitwise a corner of the child in its octant.
    for (int k = 0; k < 16; ++k) {
        int j = 0;
        for (int b = 0; b < (s == Split::All16 ? 4 : 2); ++b)
            j |= ((k >> splitChildAxis(s, b)) & 1) << b;
        const RayCoords pc = parent.corner(k), cc = parent.child(j)->corner(k);
        for (int i = 0; i < 4; ++i) EXPECT_EQ(bits(pc[i]), bits(cc[i]));
    }
}

TEST(Linetree, ChildCornersAreParentCornersOrMidpointsBitwise) {
    Tree tree(testPair());
    Cell& root = tree.root();
    tree.ensureChildren(root, Split::All16);
    expectChildrenOnParentLattice(tree, root);
    Cell& a = *root.child(5);
    tree.ensureChildren(a, Split::AC);
    expectChildrenOnParentLattice(tree, a);
    Cell& b = *a.child(3);
    tree.ensureChildren(b, Split::BD);
    expectChildrenOnParentLattice(tree, b);
    // Deep down, on an odd-sized lattice cell boundary, it still holds.
    Cell* c = &b;
    for (int d = 0; d < 15; ++d) {
        tree.ensureChildren(*c, d % 2 ? Split::AC : Split::All16);
        expectChildrenOnParentLattice(tree, *c);
        c = c->child(d % 3);
    }
}

std::set<LatticeKey> cornerKeys(const Cell& c) {
    std::set<LatticeKey> keys;
    for (int k = 0; k < 16; ++k) keys.insert(c.latticeCorner(k));
    return keys;
}

std::size_t shared(const std::set<LatticeKey>& a, const std::set<LatticeKey>& b) {
    std::size_t n = 0;
    for (const LatticeKey& k : a) n += b.count(k);
    return n;
}

TEST(Linetree, SixteenWaySplitSharesCorners) {
    Tree tree(testPair());
    Cell& parent = *tree.ensureChildren(tree.root(), Split::All16).child(6);
    tree.ensureChildren(parent, Split::All16);
    const std::set<LatticeKey> parentKeys = cornerKeys(parent);
    std::set<LatticeKey> all;
    for (int j = 0; j < 16; ++j) {
        const std::set<LatticeKey> keys = cornerKeys(*parent.child(j));
        EXPECT_EQ(keys.size(), 16u);
        all.insert(keys.begin(), keys.end());
        // A child has exactly one of its parent's corners: its outermost one.
        EXPECT_EQ(shared(keys, parentKeys), 1u);
        EXPECT_TRUE(keys.count(parent.latticeCorner(j)));
        // Siblings differing on m axes share 2^(4−m) corners.
        for (int j2 = 0; j2 < 16; ++j2) {
            if (j2 != j) {
                EXPECT_EQ(shared(keys, cornerKeys(*parent.child(j2))),
                          std::size_t(1) << (4 - std::popcount(unsigned(j ^ j2))));
            }
        }
    }
    // 3^4 distinct rays among the 256 corners; all 16 of the parent's are reused.
    EXPECT_EQ(all.size(), 81u);
    EXPECT_EQ(shared(parentKeys, all), 16u);
}

TEST(Linetree, FourWaySplitSharesCorners) {
    for (Split s : {Split::AC, Split::BD}) {
        Tree tree(testPair());
        Cell& parent = *tree.ensureChildren(tree.root(), Split::BD).child(2);
        tree.ensureChildren(parent, s);
        const std::set<LatticeKey> parentKeys = cornerKeys(parent);
        std::set<LatticeKey> all;
        for (int j = 0; j < 4; ++j) {
            const std::set<LatticeKey> keys = cornerKeys(*parent.child(j));
            all.insert(keys.begin(), keys.end());
            // SPEC 6: a child reuses 4 of its parent's rays, adjacent siblings share 8.
            EXPECT_EQ(shared(keys, parentKeys), 4u);
            for (int j2 = 0; j2 < 4; ++j2) {
                if (j2 != j) {
                    EXPECT_EQ(shared(keys, cornerKeys(*parent.child(j2))),
                              std::popcount(unsigned(j ^ j2)) == 1 ? 8u : 4u);
                }
            }
        }
        // 3·3·2·2 distinct rays among the 64 corners: 20 new ones.
        EXPECT_EQ(all.size(), 36u);
        EXPECT_EQ(shared(parentKeys, all), 16u);
    }
}

TEST(Linetree, CentreAndHalfWidthsCoverTheCell) {
    Tree tree(testPair());
    Cell* c = &tree.root();
    for (int d = 0; d < 40; ++d) {
        const RayCoords m = c->centre(), h = c->halfWidths();
        for (int i = 0; i < 4; ++i) {
            const long double lo = c->worldLo(i), hi = c->worldHi(i);
            EXPECT_GT(m[i], c->worldLo(i));
            EXPECT_LT(m[i], c->worldHi(i));
            EXPECT_LE(m[i] - (long double)h[i], lo);
            EXPECT_GE(m[i] + (long double)h[i], hi);
            EXPECT_LE(h[i], 0.5L * (hi - lo) * (1 + 1e-9L));
        }
        const Split s = d % 3 == 0 ? Split::AC : (d % 3 == 1 ? Split::BD : Split::All16);
        if (!c->canSplit(s))
            break;
        tree.ensureChildren(*c, s);
        c = c->child(d % c->childCount());
    }
}

TEST(Linetree, EnsureChildrenFirstSplitWinsAndLimits) {
    Tree tree(testPair());
    Cell& root = tree.root();
    EXPECT_THROW(tree.ensureChildren(root, Split::None), Error);
    tree.ensureChildren(root, Split::AC);
    const Cell* first = root.child(0);
    // A later call with another kind keeps the existing children.
    EXPECT_EQ(&tree.ensureChildren(root, Split::All16), &root);
    EXPECT_EQ(root.split(), Split::AC);
    EXPECT_EQ(root.childCount(), 4);
    EXPECT_EQ(root.child(0), first);
    EXPECT_EQ(tree.cellCount(), 5u);
    // At most kLatticeBits splits per axis.
    Cell* c = root.child(1);
    for (int d = 1; d < Tree::kLatticeBits; ++d) {
        ASSERT_TRUE(c->canSplit(Split::AC));
        c = tree.ensureChildren(*c, Split::AC).child(3);
    }
    EXPECT_EQ(c->latticeHi()[0] - c->latticeLo()[0], 1u);
    EXPECT_FALSE(c->canSplit(Split::AC));
    EXPECT_FALSE(c->canSplit(Split::All16));
    EXPECT_TRUE(c->canSplit(Split::BD));
    EXPECT_THROW(tree.ensureChildren(*c, Split::All16), Error);
    EXPECT_NO_THROW(tree.ensureChildren(*c, Split::BD));
    // A cell of another tree is refused.
    Tree other(testPair());
    EXPECT_THROW(tree.ensureChildren(other.root(), Split::AC), Error);
}

TEST(Linetree, PayloadInstalledOnceAndFreedWithTheTree) {
    const int before = Tag::alive.load();
    {
        Tree tree(testPair());
        Cell& root = tree.root();
        EXPECT_EQ(root.payload(), nullptr);
        const Tag* p = root.offerPayload(std::make_unique<Tag>(7));
        ASSERT_NE(p, nullptr);
        EXPECT_EQ(p->value, 7u);
        EXPECT_EQ(root.payload(), p);
        // A second offer loses: the first stays, the offered one is destroyed.
        EXPECT_EQ(root.offerPayload(std::make_unique<Tag>(8)), p);
        EXPECT_EQ(root.offerPayload(nullptr), p);
        EXPECT_EQ(Tag::alive.load(), before + 1);
        tree.ensureChildren(root, Split::All16);
        for (int j = 0; j < 16; ++j) root.child(j)->offerPayload(std::make_unique<Tag>(j));
        EXPECT_EQ(tree.payloadCount(), 17u);
        EXPECT_EQ(Tag::alive.load(), before + 17);
        EXPECT_GE(tree.bytes(), 17 * sizeof(Cell) + 17 * sizeof(Tag));
    }
    EXPECT_EQ(Tag::alive.load(), before);
}

/// The split a real caller would choose: a deterministic function of the cell.
Split chosenSplit(const Cell& c) {
    if (c.depth() == 0)
        return Split::All16;
    return cellId(c) % 2 ? Split::AC : Split::BD;
}

TEST(Linetree, ConcurrentWalkSubdivideAndPayloads) {
    const int before = Tag::alive.load();
    constexpr int kThreads = 4, kMaxDepth = 5, kPoints = 1500;
    Tree tree(testPair());
    std::atomic<int> ready{0};
    std::atomic<bool> failed{false};
    // What each thread saw: cell → its children block (child 0) and its payload.
    std::vector<std::map<const Cell*, std::pair<const Cell*, const Tag*>>> seen(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            std::mt19937_64 gen(100 + t);
            ready.fetch_add(1);
            while (ready.load() < kThreads) {
            }
            for (int n = 0; n < kPoints; ++n) {
                const RayCoords x = randomPoint(gen, tree);
                if (n % 3 == 0) {  // a pure reader
                    const Cell* leaf = tree.findLeaf(x);
                    if (!leaf || !leaf->contains(x))
                        failed = true;
                    continue;
                }
                Cell* c = &tree.root();
                while (true) {
                    const Tag* p = c->offerPayload(std::make_unique<Tag>(cellId(*c)));
                    if (!p || p->value != cellId(*c) || c->payload() != p)
                        failed = true;
                    if (c->depth() == kMaxDepth)
                        break;
                    // Mostly the deterministic choice; sometimes a conflicting one, which
                    // must leave the first split in place.
                    Split s = chosenSplit(*c);
                    if (gen() % 8 == 0)
                        s = s == Split::AC ? Split::BD : Split::AC;
                    tree.ensureChildren(*c, s);
                    if (c->split() == Split::None || !c->contains(x))
                        failed = true;
                    seen[t][c] = {c->child(0), p};
                    c = c->childContaining(x);
                }
            }
        });
    for (std::thread& th : threads) th.join();
    EXPECT_FALSE(failed.load());

    // One children block and one payload per cell, the same one every thread saw.
    std::size_t cells = 0, payloads = 0;
    tree.forEachCell([&](const Cell& c) {
        ++cells;
        if (c.payload()) {
            ++payloads;
            EXPECT_EQ(c.payload()->value, cellId(c));
        }
        for (const auto& m : seen) {
            auto it = m.find(&c);
            if (it != m.end()) {
                EXPECT_EQ(it->second.first, c.child(0));
                EXPECT_EQ(it->second.second, c.payload());
            }
        }
        if (!c.isLeaf()) {
            EXPECT_LT(c.depth(), kMaxDepth);
            for (int j = 0; j < c.childCount(); ++j) {
                EXPECT_EQ(c.child(j)->parent(), &c);
                EXPECT_EQ(c.child(j)->createdBy(), c.split());
            }
        }
    });
    EXPECT_EQ(cells, tree.cellCount());
    EXPECT_EQ(payloads, tree.payloadCount());
    // Losing payloads were all destroyed.
    EXPECT_EQ(Tag::alive.load(), before + int(payloads));
    EXPECT_GT(cells, 16u);
}

}  // namespace
}  // namespace irt
