// SPDX-License-Identifier: MIT
//
// CSG union and intersection: hits on the outer boundary only, lens faces that alternate
// between the two spheres, box ∩ sphere, nested nodes, rays from inside, tree-wide face
// and leaf indices, material inheritance, composed child transforms, and a random check
// against a sampled inside test.
#include <cmath>

#include "geometry_reference.h"
#include "util/error.h"

namespace irt {
namespace {

using test::trace;

ObjectDesc prim(ShapeDesc shape, std::string material = "",
                std::optional<TransformDesc> transform = std::nullopt) {
    ObjectDesc o;
    o.shape = std::move(shape);
    o.material = std::move(material);
    o.transform = transform;
    return o;
}

ObjectDesc node(CsgOp op, std::vector<ObjectDesc> children, std::string material = "") {
    ObjectDesc o;
    o.shape = CsgDesc{op};
    o.children = std::move(children);
    o.material = std::move(material);
    return o;
}

/// Two unit spheres at x = ∓0.5: they overlap for |x| <= 0.5.
ObjectDesc twoSpheres(CsgOp op) {
    return node(op, {prim(SphereDesc{{-0.5, 0, 0}, 1.0}), prim(SphereDesc{{0.5, 0, 0}, 1.0})}, "m");
}

TEST(GeometryCsg, UnionHitsOnlyTheOuterSurface) {
    const CsgTree tree = CsgTree::make(twoSpheres(CsgOp::Union), Transform());
    EXPECT_EQ(tree.leafCount(), 2);
    EXPECT_EQ(tree.faceCount(), 2);
    EXPECT_EQ(tree.leafFaceOffset(0), 0);
    EXPECT_EQ(tree.leafFaceOffset(1), 1);
    // Along x: in at x = −1.5 (sphere A), out at x = 1.5 (sphere B); the inner crossings
    // at x = ±0.5 are not surface.
    auto h = trace(tree, {-5, 0, 0}, {1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.5, 1e-12);
    EXPECT_EQ(h->leaf, 0);
    EXPECT_EQ(h->face, 0);
    EXPECT_VEC_NEAR(h->n, Vec3(-1, 0, 0), 1e-12);
    h = trace(tree, {-5, 0, 0}, {1, 0, 0}, 3.6);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 6.5, 1e-12);
    EXPECT_EQ(h->leaf, 1);
    EXPECT_EQ(h->face, 1);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-12);
    EXPECT_FALSE(trace(tree, {-5, 0, 0}, {1, 0, 0}, 6.6));
    // A ray through A only.
    h = trace(tree, {-1.2, 5, 0}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->leaf, 0);
    EXPECT_NEAR(h->t, 5.0 - std::sqrt(1.0 - 0.7 * 0.7), 1e-12);
    // From inside the overlap: the exit through B.
    h = trace(tree, {0, 0, 0}, {1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 1.5, 1e-12);
    EXPECT_EQ(h->leaf, 1);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-12);
    // (u,v) is the leaf's own.
    const Shape b = Shape::make(SphereDesc{{0.5, 0, 0}, 1.0}, Transform());
    auto hb = trace(b, {0, 0, 0}, {1, 0, 0});
    ASSERT_TRUE(hb);
    EXPECT_EQ(h->uv, hb->uv);
    // Bounds: the union of the leaves'.
    EXPECT_VEC_NEAR(tree.worldBounds().lo, Vec3(-1.5, -1, -1), 1e-12);
    EXPECT_VEC_NEAR(tree.worldBounds().hi, Vec3(1.5, 1, 1), 1e-12);
}

TEST(GeometryCsg, IntersectionLensFacesAlternate) {
    const CsgTree tree = CsgTree::make(twoSpheres(CsgOp::Intersection), Transform());
    // The lens is |x| <= 0.5 on the axis: entered through B's surface, left through A's.
    auto h = trace(tree, {-5, 0, 0}, {1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 4.5, 1e-12);
    EXPECT_EQ(h->leaf, 1);
    EXPECT_EQ(h->face, 1);
    EXPECT_VEC_NEAR(h->n, Vec3(-1, 0, 0), 1e-12);  // outward of B there, outward of the lens
    h = trace(tree, {-5, 0, 0}, {1, 0, 0}, 4.6);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 5.5, 1e-12);
    EXPECT_EQ(h->leaf, 0);
    EXPECT_EQ(h->face, 0);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-12);
    // The other way round the roles swap.
    h = trace(tree, {5, 0, 0}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->leaf, 0);
    EXPECT_NEAR(h->t, 4.5, 1e-12);
    // A point of the lens rim off the axis: x = 0, y² + z² = 0.75.
    h = trace(tree, {0, 5, 0}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 5.0 - std::sqrt(0.75), 1e-9);
    // Through A but not B: nothing.
    EXPECT_FALSE(trace(tree, {-1.2, 5, 0}, {0, -1, 0}));
    EXPECT_FALSE(tree.occluded({{-1.2, 5, 0}, {0, -1, 0}}, 0.0, kInfinity));
    EXPECT_TRUE(tree.occluded({{0, 5, 0}, {0, -1, 0}}, 0.0, kInfinity));
    // Bounds: the overlap of the leaves' boxes.
    EXPECT_VEC_NEAR(tree.worldBounds().lo, Vec3(-0.5, -1, -1), 1e-12);
    EXPECT_VEC_NEAR(tree.worldBounds().hi, Vec3(0.5, 1, 1), 1e-12);
}

TEST(GeometryCsg, BoxIntersectSphere) {
    // [−1,1]³ ∩ sphere of radius 1.3: flat faces near the axes, sphere at the corners.
    const CsgTree tree =
        CsgTree::make(node(CsgOp::Intersection,
                           {prim(BoxDesc{Vec3(-1), Vec3(1)}), prim(SphereDesc{{0, 0, 0}, 1.3})}),
                      Transform());
    EXPECT_EQ(tree.faceCount(), 7);
    EXPECT_EQ(tree.leafFaceOffset(1), 6);
    auto h = trace(tree, {-5, 0.1, 0.2}, {1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 4.0, 1e-12);
    EXPECT_EQ(h->face, 0);  // box −x
    EXPECT_EQ(h->leaf, 0);
    EXPECT_VEC_NEAR(h->n, Vec3(-1, 0, 0), 1e-12);
    const Vec3 diag = glm::normalize(Vec3(1, 1, 1));
    h = trace(tree, 5.0 * diag, -diag);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 5.0 - 1.3, 1e-12);
    EXPECT_EQ(h->face, 6);  // the sphere's only face, after the box's six
    EXPECT_EQ(h->leaf, 1);
    EXPECT_VEC_NEAR(h->n, diag, 1e-12);
    // From the centre up: the box's +z face.
    h = trace(tree, {0, 0, 0}, {0, 0, 2});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 0.5, 1e-12);
    EXPECT_EQ(h->face, 5);
}

TEST(GeometryCsg, NestedUnionInsideAnIntersection) {
    // (A ∪ B) ∩ box with x ∈ [−1, 1]: the box trims the union's ends.
    const CsgTree tree = CsgTree::make(
        node(CsgOp::Intersection,
             {twoSpheres(CsgOp::Union), prim(BoxDesc{{-1, -2, -2}, {1, 2, 2}}, "boxmat")}),
        Transform());
    EXPECT_EQ(tree.leafCount(), 3);
    EXPECT_EQ(tree.faceCount(), 8);
    EXPECT_EQ(tree.leafFaceOffset(2), 2);
    auto h = trace(tree, {-5, 0, 0}, {1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 4.0, 1e-12);
    EXPECT_EQ(h->leaf, 2);
    EXPECT_EQ(h->face, 2 + 0);  // box −x
    h = trace(tree, {-5, 0, 0}, {1, 0, 0}, 4.1);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 6.0, 1e-12);
    EXPECT_EQ(h->face, 2 + 1);  // box +x
    // Off the axis the spheres are narrower than the box: their surface shows.
    h = trace(tree, {-0.9, 5, 0}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->leaf, 0);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 5.0 - std::sqrt(1.0 - 0.4 * 0.4), 1e-12);
    EXPECT_FALSE(trace(tree, {-1.2, 5, 0}, {0, -1, 0}));  // in A, outside the box
    // From inside the result, leaving through B.
    h = trace(tree, {0.5, 0, 0}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->leaf, 1);
    EXPECT_NEAR(h->t, 1.0, 1e-12);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 1, 0), 1e-12);
}

TEST(GeometryCsg, LeafMaterialsInherit) {
    const ObjectDesc desc =
        node(CsgOp::Union,
             {prim(SphereDesc{}), prim(SphereDesc{}, "blue"),
              node(CsgOp::Intersection, {prim(SphereDesc{}), prim(SphereDesc{}, "white")}),
              node(CsgOp::Union, {prim(SphereDesc{}), prim(BoxDesc{}, "black")}, "green")},
             "red");
    const CsgTree tree = CsgTree::make(desc, Transform());
    ASSERT_EQ(tree.leafCount(), 6);
    const char* expected[] = {"red", "blue", "red", "white", "green", "black"};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(tree.leafMaterial(i), expected[i]) << i;
    // Depth-first numbering: face offsets follow the leaf order (box last, 6 faces).
    for (int i = 0; i < 6; ++i) EXPECT_EQ(tree.leafFaceOffset(i), i);
    EXPECT_EQ(tree.faceCount(), 11);
    // No material anywhere on the path: empty.
    const CsgTree bare = CsgTree::make(twoSpheres(CsgOp::Union), Transform());
    EXPECT_EQ(bare.leafMaterial(0), "m");
    ObjectDesc none = twoSpheres(CsgOp::Union);
    none.material.clear();
    EXPECT_EQ(CsgTree::make(none, Transform()).leafMaterial(1), "");
}

TEST(GeometryCsg, TransformsCompose) {
    // Root placed at x = 10; a child unit sphere scaled by 2 in x then moved up by 1.
    TransformDesc child;
    child.scale = {2, 1, 1};
    child.translate = {0, 1, 0};
    TransformDesc inner;
    inner.translate = {0, 0, 3};
    const ObjectDesc desc =
        node(CsgOp::Union, {prim(SphereDesc{{0, 0, 0}, 1.0}, "", child),
                            node(CsgOp::Union, {prim(SphereDesc{{0, 0, 0}, 0.5}, "", inner)})});
    ObjectDesc withTransform = desc;
    withTransform.children[1].transform = child;
    const CsgTree tree = CsgTree::make(withTransform, Transform::translate({10, 0, 0}));
    // World: ellipsoid (x−10)²/4 + (y−1)² + z² = 1; and the small sphere moved by inner,
    // then by the nested node's transform, then by the root: centre (10, 1, 3), radius
    // 0.5 scaled by (2,1,1).
    auto h = trace(tree, {20, 1, 0}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 8.0, 1e-12);
    EXPECT_EQ(h->leaf, 0);
    h = trace(tree, {20, 1, 3}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 9.0, 1e-12);
    EXPECT_EQ(h->leaf, 1);
    EXPECT_VEC_NEAR(h->p, Vec3(11, 1, 3), 1e-12);
}

TEST(GeometryCsg, ManyLeavesSpillToTheHeap) {
    // 40 disjoint spheres in a row, more than the inline span capacity, inside an
    // intersection with a long box: every crossing is found, in order.
    std::vector<ObjectDesc> spheres;
    for (int i = 0; i < 40; ++i) spheres.push_back(prim(SphereDesc{{3.0 * i, 0, 0}, 1.0}));
    const CsgTree tree = CsgTree::make(
        node(CsgOp::Intersection,
             {node(CsgOp::Union, std::move(spheres)), prim(BoxDesc{{-5, -5, -5}, {200, 5, 5}})}),
        Transform());
    double tmin = 0.0;
    for (int i = 0; i < 40; ++i) {
        for (double x : {3.0 * i - 1.0, 3.0 * i + 1.0}) {
            auto h = trace(tree, {-10, 0, 0}, {1, 0, 0}, tmin);
            ASSERT_TRUE(h) << i;
            EXPECT_NEAR(h->t, x + 10.0, 1e-12);
            EXPECT_EQ(h->leaf, i);
            tmin = h->t + 1e-6;
        }
    }
    EXPECT_FALSE(trace(tree, {-10, 0, 0}, {1, 0, 0}, tmin));
}

TEST(GeometryCsg, RefusesWhatIsNotASolidTree) {
    EXPECT_THROW(CsgTree::make(prim(SphereDesc{}), Transform()), Error);
    EXPECT_THROW(CsgTree::make(node(CsgOp::Union, {}), Transform()), Error);
    EXPECT_THROW(
        CsgTree::make(node(CsgOp::Union, {prim(SphereDesc{}), prim(DiskDesc{})}), Transform()),
        Error);
    ObjectDesc group;
    group.shape = GroupDesc{};
    group.children.push_back(prim(SphereDesc{}));
    EXPECT_THROW(CsgTree::make(node(CsgOp::Union, {prim(SphereDesc{}), group}), Transform()),
                 Error);
}

TEST(GeometryCsg, CoverBoxesAreTighterThanTheBounds) {
    // Two spheres far apart: one box each, and the gap between them in neither.
    const CsgTree apart = CsgTree::make(
        node(CsgOp::Union, {prim(SphereDesc{{-3, 0, 0}, 1.0}), prim(SphereDesc{{3, 0, 0}, 1.0})}),
        Transform());
    const std::vector<Bounds3> two = apart.coverBoxes();
    ASSERT_EQ(two.size(), 2u);
    EXPECT_VEC_NEAR(two[0].lo, Vec3(-4, -1, -1), 1e-12);
    EXPECT_VEC_NEAR(two[0].hi, Vec3(-2, 1, 1), 1e-12);
    EXPECT_VEC_NEAR(two[1].lo, Vec3(2, -1, -1), 1e-12);
    EXPECT_VEC_NEAR(two[1].hi, Vec3(4, 1, 1), 1e-12);
    EXPECT_TRUE(apart.worldBounds().contains(Vec3(0.0)));
    EXPECT_FALSE(two[0].contains(Vec3(0.0)) || two[1].contains(Vec3(0.0)));
    // (A ∪ B) ∩ box: the box, the child with the fewest boxes (one against the union's
    // two), cut to the union's bounds.
    const CsgTree cut =
        CsgTree::make(node(CsgOp::Intersection,
                           {twoSpheres(CsgOp::Union), prim(BoxDesc{{-1, -2, -2}, {1, 2, 2}})}),
                      Transform());
    const std::vector<Bounds3> halves = cut.coverBoxes();
    ASSERT_EQ(halves.size(), 1u);  // the box is the child with the fewest boxes
    EXPECT_VEC_NEAR(halves[0].lo, Vec3(-1, -1, -1), 1e-12);
    EXPECT_VEC_NEAR(halves[0].hi, Vec3(1, 1, 1), 1e-12);
    // Disjoint children of an intersection: an empty solid, covered by its (empty) bounds.
    const CsgTree none =
        CsgTree::make(node(CsgOp::Intersection,
                           {prim(SphereDesc{{-3, 0, 0}, 1.0}), prim(SphereDesc{{3, 0, 0}, 1.0})}),
                      Transform());
    ASSERT_EQ(none.coverBoxes().size(), 1u);
    EXPECT_TRUE(none.coverBoxes()[0].isEmpty());
}

TEST(GeometryCsg, ConvexPartsAreLeavesAndIntersectionsUnderUnions) {
    // ∪{sphere, box ∩ sphere, (A ∪ B) ∩ box}: the sphere and the box ∩ sphere are convex
    // parts; the last child is not convex (a union inside) and holds none reached through
    // unions only.
    const ObjectDesc rounded = node(CsgOp::Intersection, {prim(BoxDesc{{2, -1, -1}, {4, 1, 1}}),
                                                          prim(SphereDesc{{3, 0, 0}, 1.3})});
    const ObjectDesc trimmed = node(
        CsgOp::Intersection, {twoSpheres(CsgOp::Union), prim(BoxDesc{{-1, -2, -2}, {1, 2, 2}})});
    const CsgTree tree = CsgTree::make(
        node(CsgOp::Union, {prim(SphereDesc{{-4, 0, 0}, 1.0}), rounded, trimmed}), Transform());
    ASSERT_EQ(tree.convexParts().size(), 2u);
    // A line along x through the first part (x ∈ [−5, −3]) and the second ([2, 4], cut to
    // the sphere's x ∈ [1.7, 4.3]).
    const Ray line{{-10, 0, 0}, {1, 0, 0}};
    EXPECT_NEAR(tree.partChord(tree.convexParts()[0], line, 0.0, kInfinity), 2.0, 1e-12);
    EXPECT_NEAR(tree.partChord(tree.convexParts()[1], line, 0.0, kInfinity), 2.0, 1e-12);
    EXPECT_NEAR(tree.partChord(tree.convexParts()[1], line, 0.0, 13.0), 1.0, 1e-12);
    EXPECT_EQ(tree.partChord(tree.convexParts()[0], {{-10, 3, 0}, {1, 0, 0}}, 0.0, kInfinity), 0.0);
    // An intersection at the root of convex leaves is one convex part.
    EXPECT_EQ(CsgTree::make(rounded, Transform()).convexParts().size(), 1u);
    EXPECT_TRUE(CsgTree::make(trimmed, Transform()).convexParts().empty());
}

TEST(GeometryCsg, CoverBoxesHoldEveryPointOfTheSolid) {
    // Random trees (A op B) op C of spheres, boxes, cylinders and cones under random
    // placements: every sampled point inside the solid lies in one of its cover boxes.
    std::mt19937_64 rng(20261214);
    int inside = 0;
    for (int i = 0; i < 200; ++i) {
        const CsgOp inner = i % 2 ? CsgOp::Union : CsgOp::Intersection;
        const CsgOp outer = (i / 2) % 2 ? CsgOp::Union : CsgOp::Intersection;
        const Transform place = test::randomPlacement(rng);
        std::vector<test::Reference> refs;
        std::vector<ObjectDesc> leaves;
        for (int k = 0; k < 3; ++k) {
            const ShapeDesc shape = test::randomShape(rng, static_cast<int>(rng() % 4));
            refs.emplace_back(shape, place);
            leaves.push_back(prim(shape));
        }
        ObjectDesc pair = node(inner, {leaves[0], leaves[1]});
        const CsgTree tree = CsgTree::make(node(outer, {pair, leaves[2]}), place);
        auto combine = [](CsgOp op, double a, double b) {
            return op == CsgOp::Union ? std::min(a, b) : std::max(a, b);
        };
        const auto f = [&](const Vec3& p) {
            return combine(outer, combine(inner, refs[0].implicit(p), refs[1].implicit(p)),
                           refs[2].implicit(p));
        };
        const std::vector<Bounds3> cover = tree.coverBoxes();
        Bounds3 all;
        for (const test::Reference& r : refs) all.extend(r.shape().worldBounds());
        for (int j = 0; j < 400; ++j) {
            const Vec3 p = all.lo + all.diagonal() * test::uniformVec(rng, 0, 1);
            if (!(f(p) < -1e-9))
                continue;
            ++inside;
            const bool covered = std::any_of(cover.begin(), cover.end(),
                                             [&](const Bounds3& b) { return b.contains(p); });
            EXPECT_TRUE(covered) << "tree " << i << " point " << j;
        }
    }
    EXPECT_GT(inside, 2000);
}

TEST(GeometryCsg, RandomRaysAgainstSampledInsideTest) {
    // Random two-leaf trees (sphere/box/cylinder/cone) under random placements: the hit is
    // on the named leaf's surface and on the boundary of the combined solid, and no point
    // of the ray before it is inside (or, from inside, outside) the combined solid.
    std::mt19937_64 rng(2024);
    int hits = 0, rays = 0;
    for (int i = 0; i < 200; ++i) {
        const CsgOp op = i % 2 ? CsgOp::Union : CsgOp::Intersection;
        const Transform place = test::randomPlacement(rng);
        std::vector<test::Reference> refs;
        std::vector<ObjectDesc> children;
        for (int k = 0; k < 2; ++k) {
            const ShapeDesc shape = test::randomShape(rng, static_cast<int>(rng() % 4));
            refs.emplace_back(shape, place);
            children.push_back(prim(shape));
        }
        const CsgTree tree = CsgTree::make(node(op, std::move(children)), place);
        const auto f = [&](const Vec3& p) {  // combined implicit: max for ∩, min for ∪
            const double a = refs[0].implicit(p), b = refs[1].implicit(p);
            return op == CsgOp::Union ? std::min(a, b) : std::max(a, b);
        };
        Bounds3 box = refs[0].shape().worldBounds();
        box.extend(refs[1].shape().worldBounds());
        const double scale = glm::length(box.diagonal());
        const double tol = 1e-8 * scale;
        for (int j = 0; j < 100; ++j) {
            const Vec3 origin = box.center() + scale * test::uniformVec(rng, -1.0, 1.0);
            const Vec3 dir = box.lo + box.diagonal() * test::uniformVec(rng, 0, 1) - origin;
            const double f0 = f(origin);
            if (std::abs(f0) < 1e-3)
                continue;
            ++rays;
            auto h = trace(tree, origin, dir);
            const double tEnd = h ? h->t : 4.0;
            if (h) {
                ++hits;
                EXPECT_NEAR(refs[h->leaf].implicit(h->p), 0.0, tol);
                EXPECT_NEAR(f(h->p), 0.0, tol);
                EXPECT_GE(h->face, tree.leafFaceOffset(h->leaf));
                EXPECT_LT(h->face, h->leaf + 1 < tree.leafCount() ? tree.leafFaceOffset(h->leaf + 1)
                                                                  : tree.faceCount());
                // Entering from outside (normal against the ray), leaving from inside.
                if (f0 > 0)
                    EXPECT_LE(glm::dot(h->n, dir), 1e-9 * glm::length(dir));
                else
                    EXPECT_GE(glm::dot(h->n, dir), -1e-9 * glm::length(dir));
            } else {
                EXPECT_GT(f0, 0.0);  // from inside a bounded solid there is always an exit
            }
            for (int k = 0; k < 64; ++k) {
                const double v = f(origin + tEnd * (k + 0.5) / 64.0 * dir);
                if (f0 > 0)
                    EXPECT_GT(v, -tol) << "a nearer entry was missed";
                else
                    EXPECT_LT(v, tol) << "a nearer exit was missed";
            }
        }
    }
    EXPECT_GT(hits, rays / 5);
    EXPECT_GT(rays - hits, rays / 10);
}

}  // namespace
}  // namespace irt
