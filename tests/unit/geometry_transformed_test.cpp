// SPDX-License-Identifier: MIT
//
// Primitives under translation, rotation, non-uniform scale and mirroring: hits and
// normals against the analytic transformed surfaces, and world bounds that hold every
// surface point and, for spheres and boxes, touch the surface.
#include <cmath>

#include "geometry_reference.h"

namespace irt {
namespace {

using test::makeShape;
using test::trace;
using test::transformOf;

TEST(GeometryTransformed, EllipsoidByHand) {
    // x²/4 + y² + z² = 1.
    const Shape s = makeShape(SphereDesc{{0, 0, 0}, 1.0}, transformOf({}, {}, {2, 1, 1}));
    auto h = trace(s, {10, 0, 0}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 8.0, 1e-12);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-12);
    // At (√2, √½, 0) the gradient is (x/2, 2y, 0).
    const Vec3 p(std::sqrt(2.0), std::sqrt(0.5), 0.0);
    const Vec3 n = glm::normalize(Vec3(p.x / 2.0, 2.0 * p.y, 0.0));
    h = trace(s, p + 3.0 * n + Vec3(0, 0, 1), -3.0 * n - Vec3(0, 0, 1));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 1.0, 1e-12);
    EXPECT_VEC_NEAR(h->n, n, 1e-12);
}

TEST(GeometryTransformed, EllipsoidNormalsFollowTheGradient) {
    // F(p) = |q|² − 1 with q = M⁻¹p, so ∇F = 2·M⁻ᵀ·q (3×3 part).
    const Transform m = transformOf({1, 2, 3}, {30, 45, 60}, {2, 1, 0.5});
    const Shape s = makeShape(SphereDesc{{0, 0, 0}, 1.0}, m);
    const glm::dmat4 inv = glm::inverse(m.matrix());
    std::mt19937_64 rng(11);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 local = test::unitVec(rng);
        const Vec3 p = Vec3(m.matrix() * glm::dvec4(local, 1.0));
        const Vec3 grad = glm::normalize(glm::transpose(glm::dmat3(inv)) * local);
        Vec3 w = test::unitVec(rng);
        if (glm::dot(w, grad) < 0.0)
            w = -w;
        if (glm::dot(w, grad) < 0.1)
            continue;
        auto h = trace(s, p + 4.0 * w, -w);
        ASSERT_TRUE(h);
        EXPECT_NEAR(h->t, 4.0, 1e-9);
        EXPECT_VEC_NEAR(h->p, p, 1e-9);
        EXPECT_VEC_NEAR(h->n, grad, 1e-9);
        const Vec3 q = Vec3(inv * glm::dvec4(h->p, 1.0));
        EXPECT_NEAR(glm::dot(q, q), 1.0, 1e-9);
    }
}

TEST(GeometryTransformed, RotatedScaledBoxKeepsItsLocalFaces) {
    // [−1,1]³ scaled 2 in x, then turned 90° about z: local +x now faces world +y.
    const Shape s =
        makeShape(BoxDesc{Vec3(-1), Vec3(1)}, transformOf({0, 0, 1}, {0, 0, 90}, {2, 1, 1}));
    auto h = trace(s, {0.3, 10, 1.2}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 8.0, 1e-12);
    EXPECT_EQ(h->face, 1);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 1, 0), 1e-12);
    h = trace(s, {10, 0.3, 1.2}, {-1, 0, 0});  // world +x is local −y
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 9.0, 1e-12);
    EXPECT_EQ(h->face, 2);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-12);
    h = trace(s, {0, 0, 10}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 8.0, 1e-12);
    EXPECT_EQ(h->face, 5);
}

TEST(GeometryTransformed, EllipticCylinder) {
    // x²/4 + y² <= 1, 0 <= z <= 3.
    const Shape s =
        makeShape(CylinderDesc{{0, 0, 0}, {0, 0, 1}, 1.0}, transformOf({}, {}, {2, 1, 3}));
    auto h = trace(s, {5, 0, 1}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 3.0, 1e-12);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-12);
    const Vec3 p(std::sqrt(2.0), std::sqrt(0.5), 1.5);
    h = trace(s, p + Vec3(3, 0, 0), {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.0, 1e-12);
    EXPECT_VEC_NEAR(h->n, glm::normalize(Vec3(p.x / 4.0, p.y, 0.0)), 1e-12);
    h = trace(s, {1.5, 0, 10}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 2);
    EXPECT_NEAR(h->t, 7.0, 1e-12);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), 1e-12);
}

TEST(GeometryTransformed, MirroringKeepsNormalsOutward) {
    const Shape s = makeShape(SphereDesc{{0.5, 0, 0}, 1.0}, transformOf({}, {}, {-1, 1, 1}));
    auto h = trace(s, {5, 0, 0}, {-1, 0, 0});  // the sphere now sits at x = −0.5
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 4.5, 1e-12);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-12);
    const Shape box = makeShape(BoxDesc{{0, 0, 0}, {1, 1, 1}}, transformOf({}, {}, {1, 1, -2}));
    h = trace(box, {0.5, 0.5, 5}, {0, 0, -1});  // local z = 0 is now the top
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 5.0, 1e-12);
    EXPECT_EQ(h->face, 4);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), 1e-12);
    // A disk keeps its given normal carried by the inverse transpose: mirrored, it turns.
    const Shape disk =
        makeShape(DiskDesc{{0, 0, 0}, {0, 0, 1}, 1.0}, transformOf({}, {}, {1, 1, -1}));
    h = trace(disk, {0, 0, 5}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, -1), 1e-12);
}

TEST(GeometryTransformed, BoundsHoldSurfacePoints) {
    std::mt19937_64 rng(5);
    for (int kind = 0; kind < 6; ++kind) {
        for (int i = 0; i < 30; ++i) {
            const test::Reference ref(test::randomShape(rng, kind), test::randomPlacement(rng));
            const Bounds3 b = ref.shape().worldBounds();
            ASSERT_FALSE(b.isEmpty());
            const double tol = 1e-9 * glm::length(b.diagonal());
            Bounds3 seen;
            for (int j = 0; j < 400; ++j) {
                const Vec3 p = ref.sample(rng).p;
                seen.extend(p);
                EXPECT_TRUE(Bounds3(b.lo - tol, b.hi + tol).contains(p)) << kind;
            }
            // Sampling comes close to every side of the box (none is far too loose); a
            // polygon's box is its vertices' box.
            if (const auto* poly = std::get_if<PolygonDesc>(&ref.desc())) {
                Bounds3 vb;
                for (const Vec3& v : poly->vertices) vb.extend(ref.toWorld(v));
                EXPECT_VEC_NEAR(b.lo, vb.lo, tol);
                EXPECT_VEC_NEAR(b.hi, vb.hi, tol);
                continue;
            }
            for (int a = 0; a < 3; ++a) {
                EXPECT_LT(seen.lo[a] - b.lo[a], 0.2 * glm::length(b.diagonal())) << kind;
                EXPECT_LT(b.hi[a] - seen.hi[a], 0.2 * glm::length(b.diagonal())) << kind;
            }
        }
    }
}

TEST(GeometryTransformed, SphereAndBoxBoundsAreTight) {
    std::mt19937_64 rng(6);
    for (int i = 0; i < 100; ++i) {
        const Transform m = test::randomPlacement(rng);
        const SphereDesc sd{test::uniformVec(rng, -1, 1), test::uniform(rng, 0.5, 2.0)};
        const test::Reference ref(sd, m);
        const Bounds3 b = ref.shape().worldBounds();
        // The point of the ellipsoid furthest along world axis i: c + M·(Mᵀeᵢ)/|Mᵀeᵢ| in
        // the unit sphere's coordinates.
        const glm::dmat3 m3 = glm::dmat3(m.matrix()) * sd.radius;
        const Vec3 c = Vec3(m.matrix() * glm::dvec4(sd.center, 1.0));
        for (int a = 0; a < 3; ++a) {
            Vec3 e(0.0);
            e[a] = 1.0;
            const Vec3 dir = glm::transpose(m3) * e;
            const Vec3 top = c + m3 * (dir / glm::length(dir));
            EXPECT_NEAR(ref.implicit(top), 0.0, 1e-12);
            EXPECT_NEAR(b.hi[a], top[a], 1e-12);
            EXPECT_NEAR(b.lo[a], 2.0 * c[a] - top[a], 1e-12);
        }
        // A box's bounds are its transformed corners' extremes.
        const BoxDesc bd{Vec3(-1, -0.5, 0), Vec3(1, 2, 0.3)};
        const Bounds3 bb = makeShape(bd, m).worldBounds();
        Bounds3 corners;
        for (int k = 0; k < 8; ++k)
            corners.extend(Vec3(m.matrix() * glm::dvec4(Bounds3(bd.min, bd.max).corner(k), 1.0)));
        EXPECT_VEC_NEAR(bb.lo, corners.lo, 1e-12);
        EXPECT_VEC_NEAR(bb.hi, corners.hi, 1e-12);
    }
}

TEST(GeometryTransformed, CylinderBoundsTouchTheRims) {
    // The image of a rim is an ellipse c + cos φ·U + sin φ·V: its extent along axis i is
    // √(Uᵢ² + Vᵢ²), for any orthonormal pair (e1, e2) normal to the axis.
    std::mt19937_64 rng(8);
    for (int i = 0; i < 100; ++i) {
        const Transform m = test::randomPlacement(rng);
        const ConeDesc cd = std::get<ConeDesc>(test::randomShape(rng, 3));
        const Bounds3 b = makeShape(cd, m).worldBounds();
        const Vec3 a = glm::normalize(cd.top - cd.base);
        const Vec3 e1 = test::perpendicular(a), e2 = glm::cross(a, e1);
        Bounds3 expect;
        for (const auto& [center, r] :
             {std::pair{cd.base, cd.radius}, std::pair{cd.top, cd.topRadius}}) {
            const Vec3 c = Vec3(m.matrix() * glm::dvec4(center, 1.0));
            const Vec3 u = glm::dmat3(m.matrix()) * (r * e1), v = glm::dmat3(m.matrix()) * (r * e2);
            const Vec3 half = glm::sqrt(u * u + v * v);
            expect.extend(c - half);
            expect.extend(c + half);
        }
        EXPECT_VEC_NEAR(b.lo, expect.lo, 1e-12);
        EXPECT_VEC_NEAR(b.hi, expect.hi, 1e-12);
    }
}

}  // namespace
}  // namespace irt
