// SPDX-License-Identifier: MIT
//
// Tests of the CSG face-coverage proof (interp/coverage.h proveCsgCoverage): on random
// unions and intersections of transformed spheres, boxes, cylinders and cones, every cell it
// accepts must have every sampled ray's first hit on the CSG (the real CsgTree::intersect)
// at the claimed leaf face; cells it must refuse (rays that reach another leaf first, or
// leave the face) occur, and accepted cells occur for unions and intersections alike.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/shape.h"
#include "interp/coverage.h"

namespace irt {
namespace {

class Random {
public:
    explicit Random(std::uint64_t seed) : rng_(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng_);
    }

private:
    std::mt19937_64 rng_;
};

ObjectDesc prim(ShapeDesc shape, const TransformDesc& t) {
    ObjectDesc o;
    o.shape = std::move(shape);
    o.transform = t;
    return o;
}

ObjectDesc node(CsgOp op, std::vector<ObjectDesc> children) {
    ObjectDesc o;
    o.shape = CsgDesc{op};
    o.children = std::move(children);
    return o;
}

ObjectDesc randomLeaf(Random& rnd) {
    TransformDesc t;
    t.rotateDeg = {rnd.uniform(-90, 90), rnd.uniform(-90, 90), rnd.uniform(-90, 90)};
    t.scale = {rnd.uniform(0.6, 1.4), rnd.uniform(0.6, 1.4), rnd.uniform(0.6, 1.4)};
    t.translate = {rnd.uniform(-0.7, 0.7), rnd.uniform(-0.7, 0.7), rnd.uniform(-0.7, 0.7)};
    switch (static_cast<int>(rnd.uniform(0, 4))) {
        case 0:
            return prim(SphereDesc{{0, 0, 0}, 0.8}, t);
        case 1:
            return prim(BoxDesc{{-0.6, -0.6, -0.6}, {0.6, 0.6, 0.6}}, t);
        case 2:
            return prim(CylinderDesc{{0, 0, -0.6}, {0, 0, 0.6}, 0.6}, t);
        default:
            return prim(ConeDesc{{0, 0, -0.6}, {0, 0, 0.6}, 0.7, 0.3}, t);
    }
}

/// A union, an intersection, or a union of an intersection and a leaf.
ObjectDesc randomTree(Random& rnd, int kind) {
    switch (kind) {
        case 0:
            return node(CsgOp::Union, {randomLeaf(rnd), randomLeaf(rnd), randomLeaf(rnd)});
        case 1:
            return node(CsgOp::Intersection, {randomLeaf(rnd), randomLeaf(rnd)});
        default:
            return node(
                CsgOp::Union,
                {node(CsgOp::Intersection, {randomLeaf(rnd), randomLeaf(rnd)}), randomLeaf(rnd)});
    }
}

RayCoords randomPoint(Random& rnd, const CellRays& cell) {
    RayCoords x;
    for (int j = 0; j < 4; ++j) x[j] = cell.centre[j] + cell.delta[j] * rnd.uniform(-1, 1);
    return x;
}

/// (leaf, tree-wide face) of the line's first hit on the tree; (−1, −1) on a miss.
std::pair<int, int> firstHit(const CsgTree& tree, const Ray& line) {
    SurfaceHit hit;
    if (!tree.intersect(line, 0.0, kInfinity, &hit))
        return {-1, -1};
    return {hit.leaf, hit.face};
}

TEST(CsgCoverage, AcceptedCellsHitTheLeafFaceFirstEverywhere) {
    Random rnd(91);
    for (int kind = 0; kind < 3; ++kind) {
        int accepted = 0, refusedWithAMiss = 0, total = 0;
        for (int n = 0; n < 1500; ++n) {
            const CsgTree tree = CsgTree::make(randomTree(rnd, kind), Transform());
            const Bounds3 b = tree.worldBounds();
            if (b.isEmpty())
                continue;
            const auto pairs = makeFacePairs(b, 1e-3);
            const FacePair fp = pairs[static_cast<int>(rnd.uniform(0, 6))];
            Vec3 dir(rnd.uniform(-0.9, 0.9), rnd.uniform(-0.9, 0.9), rnd.uniform(-0.9, 0.9));
            dir[fp.axis] = fp.sign;
            Vec3 target;
            for (int k = 0; k < 3; ++k) target[k] = rnd.uniform(b.lo[k], b.hi[k]);
            const double t0 = (fp.front - target[fp.axis]) / dir[fp.axis];
            const double t1 = (fp.back - target[fp.axis]) / dir[fp.axis];
            CellRays cell{fp,
                          {target[fp.u] + t0 * dir[fp.u], target[fp.v] + t0 * dir[fp.v],
                           target[fp.u] + t1 * dir[fp.u], target[fp.v] + t1 * dir[fp.v]},
                          {}};
            const auto [leaf, face] = firstHit(tree, fromCoords(fp, cell.centre));
            if (leaf < 0)
                continue;
            const double scale =
                glm::length(b.diagonal()) * std::pow(10.0, rnd.uniform(-3.5, -0.8));
            for (double& d : cell.delta) d = scale * rnd.uniform(0.2, 1.0);
            ++total;
            Bounds3 hits;
            const bool ok =
                proveCsgCoverage(cell, tree, leaf, face - tree.leafFaceOffset(leaf), &hits);
            bool anyMiss = false;
            for (int i = 0; i < 16 && !anyMiss; ++i)
                anyMiss = firstHit(tree, fromCoords(fp, cellCorner(cell, i))) !=
                          std::pair<int, int>{leaf, face};
            for (int s = 0; s < 300 && !anyMiss; ++s) {
                const Ray line = fromCoords(fp, randomPoint(rnd, cell));
                SurfaceHit hit;
                anyMiss = !tree.intersect(line, 0.0, kInfinity, &hit) || hit.leaf != leaf ||
                          hit.face != face;
                if (ok && !anyMiss) {
                    const Vec3 p = line.at(hit.t);
                    EXPECT_TRUE(hits.contains(p)) << "hit box, case " << n;
                }
            }
            ASSERT_FALSE(ok && anyMiss)
                << "accepted a CSG cell with a ray off the face, kind " << kind << " case " << n;
            accepted += ok;
            refusedWithAMiss += anyMiss;
        }
        EXPECT_GT(accepted, total / 10) << kind;
        EXPECT_GT(refusedWithAMiss, total / 20) << kind;
        std::cout << "CSG kind " << kind << ": " << accepted << " of " << total << " accepted, "
                  << refusedWithAMiss << " with a ray off the face\n";
    }
}

TEST(CsgCoverage, RefusesWhereAnotherLeafComesFirstOrTheCallIsWrong) {
    // A unit sphere at x = −0.5 and, ahead of it along +x and off to the side, a box
    // x ∈ [−2.5, −2], y, z ∈ [0.5, 1]. Straight lines along +x at (y, z).
    ObjectDesc a;
    a.shape = SphereDesc{{-0.5, 0, 0}, 1.0};
    ObjectDesc box;
    box.shape = BoxDesc{{-2.5, 0.5, 0.5}, {-2.0, 1.0, 1.0}};
    const CsgTree both = CsgTree::make(node(CsgOp::Union, {a, box}), Transform());
    const auto pairs = makeFacePairs(both.worldBounds(), 1e-3);
    const FacePair px = pairs[0];
    ASSERT_EQ(px.axis, 0);
    ASSERT_EQ(px.sign, 1);
    auto cell = [&](double y, double z, double h) {
        return CellRays{px, {y, z, y, z}, {h, h, h, h}};
    };
    EXPECT_EQ(firstHit(both, fromCoords(px, {0.1, 0.1, 0.1, 0.1})).first, 0);
    // Far from the box: the shaft from the front face to the hits misses its bounds.
    EXPECT_TRUE(proveCsgCoverage(cell(0.1, 0.1, 0.01), both, 0, 0));
    EXPECT_TRUE(proveCsgCoverage(cell(0.6, 0.3, 0.03), both, 0, 0));
    // Wrong leaf, face or index: refused.
    EXPECT_FALSE(proveCsgCoverage(cell(0.1, 0.1, 0.01), both, 1, 0));
    EXPECT_FALSE(proveCsgCoverage(cell(0.1, 0.1, 0.01), both, 0, 1));
    EXPECT_FALSE(proveCsgCoverage(cell(0.1, 0.1, 0.01), both, 2, 0));
    // Just below the box: the centre ray passes it and hits the sphere, but rays of the
    // cell with z ≥ 0.5 hit the box first.
    const CellRays under = cell(0.6, 0.48, 0.03);
    EXPECT_EQ(firstHit(both, fromCoords(px, under.centre)).first, 0);
    EXPECT_EQ(firstHit(both, fromCoords(px, {0.6, 0.505, 0.6, 0.505})).first, 1);
    EXPECT_FALSE(proveCsgCoverage(under, both, 0, 0));
    // Across the sphere's rim: the leaf's own coverage fails.
    EXPECT_FALSE(proveCsgCoverage(cell(0.0, -0.995, 0.01), both, 0, 0));

    // The intersection of unit spheres at x = ∓0.5 (a lens): seen along +x, the lens is
    // bounded on the left by the right sphere's surface. Its hits near the axis (x ≈ −0.5)
    // lie deep inside the left sphere, so the proof holds with the left sphere in the
    // "containing" class.
    ObjectDesc b;
    b.shape = SphereDesc{{0.5, 0, 0}, 1.0};
    const CsgTree lens = CsgTree::make(node(CsgOp::Intersection, {a, b}), Transform());
    const auto lensPairs = makeFacePairs(lens.worldBounds(), 1e-3);
    const FacePair lx = lensPairs[0];
    const CellRays lensCell{lx, {0.05, 0.05, 0.05, 0.05}, {0.01, 0.01, 0.01, 0.01}};
    EXPECT_EQ(firstHit(lens, fromCoords(lx, lensCell.centre)).first, 1);
    EXPECT_TRUE(proveCsgCoverage(lensCell, lens, 1, 0));
    EXPECT_FALSE(proveCsgCoverage(lensCell, lens, 0, 0));
}

}  // namespace
}  // namespace irt
