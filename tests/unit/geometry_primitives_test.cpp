// SPDX-License-Identifier: MIT
//
// Every primitive against hand-computed hits: t, point, normal, face index and (u,v) on
// each face, misses just outside an edge, rays from inside, tmin/tmax windows, and the
// degenerate inputs Shape::make refuses.
#include <cmath>
#include <numbers>
#include <vector>

#include "geometry_test_util.h"
#include "util/error.h"

namespace irt {
namespace {

using test::makeShape;
using test::trace;

constexpr double kTol = 1e-12;

TEST(GeometryPrimitives, SphereHitsAndUv) {
    const Shape s = makeShape(SphereDesc{{1, 2, 3}, 2.0});
    EXPECT_EQ(s.kind(), Shape::Kind::Sphere);
    EXPECT_EQ(s.faceCount(), 1);
    EXPECT_TRUE(s.isSolid());

    auto h = trace(s, {1, 2, 10}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 5.0, kTol);
    EXPECT_EQ(h->face, 0);
    EXPECT_EQ(h->leaf, 0);
    EXPECT_VEC_NEAR(h->p, Vec3(1, 2, 5), kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), kTol);
    EXPECT_NEAR(h->uv.x, 0.5, kTol);  // +z faces u = 0.5
    EXPECT_NEAR(h->uv.y, 0.5, kTol);  // on the equator

    // A direction that is not unit length: t is in its units.
    h = trace(s, {10, 2, 3}, {-2, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.5, kTol);
    EXPECT_VEC_NEAR(h->p, Vec3(3, 2, 3), kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), kTol);
    EXPECT_NEAR(h->uv.x, 0.75, kTol);  // a quarter turn from +z towards +x
    EXPECT_NEAR(h->uv.y, 0.5, kTol);

    // The poles: v = 1 at +y, 0 at −y.
    h = trace(s, {1, 10, 3}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_VEC_NEAR(h->p, Vec3(1, 4, 3), kTol);
    EXPECT_NEAR(h->uv.y, 1.0, kTol);
    h = trace(s, {1, -10, 3}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->uv.y, 0.0, kTol);

    // Latitude 30°: v = (90 + 30) / 180.
    const double a = std::numbers::pi / 6;
    h = trace(s, Vec3(1, 2, 3) + 5.0 * Vec3(0, std::sin(a), std::cos(a)),
              -Vec3(0, std::sin(a), std::cos(a)));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.0, 1e-12);
    EXPECT_NEAR(h->uv.y, 120.0 / 180.0, 1e-12);
    EXPECT_NEAR(h->uv.x, 0.5, 1e-12);
}

TEST(GeometryPrimitives, SphereInsideWindowsAndMisses) {
    const Shape s = makeShape(SphereDesc{{1, 2, 3}, 2.0});
    // From the centre: the exit, with the outward normal.
    auto h = trace(s, {1, 2, 3}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 2.0, kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 1, 0), kTol);
    // A hit beyond tmax is a miss; past tmin the far side is the hit.
    EXPECT_FALSE(trace(s, {1, 2, 10}, {0, 0, -1}, 0.0, 4.9));
    EXPECT_TRUE(trace(s, {1, 2, 10}, {0, 0, -1}, 0.0, 5.1));
    h = trace(s, {1, 2, 10}, {0, 0, -1}, 6.0);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 9.0, kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, -1), kTol);
    EXPECT_FALSE(trace(s, {1, 2, 10}, {0, 0, -1}, 9.1));
    // Behind the origin.
    EXPECT_FALSE(trace(s, {1, 2, 10}, {0, 0, 1}));
    // Just outside and just inside the silhouette.
    EXPECT_FALSE(trace(s, {3.0001, 2, 10}, {0, 0, -1}));
    EXPECT_TRUE(trace(s, {2.9999, 2, 10}, {0, 0, -1}));
    EXPECT_TRUE(s.occluded({{1, 2, 10}, {0, 0, -1}}, 0.0, 6.0));
    EXPECT_FALSE(s.occluded({{1, 2, 10}, {0, 0, -1}}, 0.0, 4.0));
}

TEST(GeometryPrimitives, SphereGrazingRays) {
    const Shape s = makeShape(SphereDesc{{0, 0, 0}, 1.0});
    // Tangent lines far from the sphere: Δ ≈ 0 after cancellation in b² − ac.
    for (double far : {10.0, 1e3, 1e6}) {
        auto in = trace(s, {1.0 - 1e-7, 0, far}, {0, 0, -1});
        ASSERT_TRUE(in) << far;
        EXPECT_NEAR(in->t, far, 1e-3);
        EXPECT_NEAR(glm::length(in->p), 1.0, 1e-9);
        EXPECT_FALSE(trace(s, {1.0 + 1e-7, 0, far}, {0, 0, -1})) << far;
    }
    // Exactly tangent: if reported, the point is the tangent point.
    if (auto h = trace(s, {1, 0, 5}, {0, 0, -1})) {
        EXPECT_NEAR(h->t, 5.0, 1e-6);
        EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), 1e-6);
    }
}

TEST(GeometryPrimitives, BoxEachFace) {
    const Vec3 lo(-1, -2, -3), hi(1, 2, 3);
    const Shape s = makeShape(BoxDesc{lo, hi});
    EXPECT_EQ(s.faceCount(), 6);
    const Vec3 inner(0.5, -0.7, 1.2);  // a point inside, off-centre
    const int uAxis[3] = {2, 0, 0}, vAxis[3] = {1, 2, 1};
    for (int face = 0; face < 6; ++face) {
        const int axis = face / 2;
        const double sign = (face & 1) ? 1.0 : -1.0;
        Vec3 origin = inner, dir(0.0);
        origin[axis] = sign * 10.0;
        dir[axis] = -sign * 2.0;
        auto h = trace(s, origin, dir);
        ASSERT_TRUE(h) << face;
        const double wall = (face & 1) ? hi[axis] : lo[axis];
        EXPECT_EQ(h->face, face);
        EXPECT_NEAR(h->t, (10.0 - std::abs(wall)) / 2.0, kTol) << face;
        Vec3 p = inner;
        p[axis] = wall;
        EXPECT_VEC_NEAR(h->p, p, kTol);
        Vec3 n(0.0);
        n[axis] = sign;
        EXPECT_VEC_NEAR(h->n, n, kTol);
        const int u = uAxis[axis], v = vAxis[axis];
        EXPECT_NEAR(h->uv.x, (p[u] - lo[u]) / (hi[u] - lo[u]), kTol) << face;
        EXPECT_NEAR(h->uv.y, (p[v] - lo[v]) / (hi[v] - lo[v]), kTol) << face;
    }
}

TEST(GeometryPrimitives, BoxInsideEdgesAndParallelRays) {
    const Shape s = makeShape(BoxDesc{{-1, -2, -3}, {1, 2, 3}});
    auto h = trace(s, {0, 0, 0}, {0, 0, 1});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.0, kTol);
    EXPECT_EQ(h->face, 5);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), kTol);
    // Just outside and inside the edge y = 2.
    EXPECT_FALSE(trace(s, {-5, 2.001, 0}, {1, 0, 0}));
    EXPECT_TRUE(trace(s, {-5, 1.999, 0}, {1, 0, 0}));
    // Parallel to the x faces: inside the x slab it hits a y face, outside it misses.
    h = trace(s, {0.5, -5, 0}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 2);
    EXPECT_NEAR(h->t, 3.0, kTol);
    EXPECT_FALSE(trace(s, {1.5, -5, 0}, {0, 1, 0}));
    // Through an edge (x = -1, y = -2) and through a corner: one of the faces meeting there.
    h = trace(s, {-3, -4, 0}, {1, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 2.0, kTol);
    EXPECT_TRUE(h->face == 0 || h->face == 2) << h->face;
    EXPECT_VEC_NEAR(h->p, Vec3(-1, -2, 0), kTol);
    h = trace(s, {-2, -3, -4}, {1, 1, 1});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 1.0, kTol);
    EXPECT_TRUE(h->face == 0 || h->face == 2 || h->face == 4) << h->face;
    // Leaving through the opposite corner from inside.
    h = trace(s, {0, 0, 0}, {1, 2, 3});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 1.0, kTol);
    EXPECT_TRUE(h->face == 1 || h->face == 3 || h->face == 5) << h->face;
    // Window.
    EXPECT_FALSE(trace(s, {-5, 0, 0}, {1, 0, 0}, 0.0, 3.9));
    h = trace(s, {-5, 0, 0}, {1, 0, 0}, 4.0);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 6.0, kTol);
    EXPECT_EQ(h->face, 1);
}

TEST(GeometryPrimitives, CylinderSideAndCaps) {
    // Axis +y from the origin, height 2, radius 1.5.
    const Shape s = makeShape(CylinderDesc{{0, 0, 0}, {0, 2, 0}, 1.5});
    EXPECT_EQ(s.faceCount(), 3);
    auto h = trace(s, {5, 1, 0}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.5, kTol);
    EXPECT_EQ(h->face, 0);
    EXPECT_VEC_NEAR(h->p, Vec3(1.5, 1, 0), kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(1, 0, 0), kTol);
    EXPECT_NEAR(h->uv.y, 0.5, kTol);
    // u turns right-handed about base → top: +90° about +y takes +x to −z.
    auto q = trace(s, {0, 0.5, -5}, {0, 0, 1});
    ASSERT_TRUE(q);
    EXPECT_VEC_NEAR(q->n, Vec3(0, 0, -1), kTol);
    EXPECT_NEAR(q->uv.y, 0.25, kTol);
    EXPECT_NEAR(std::fmod(q->uv.x - h->uv.x + 1.0, 1.0), 0.25, 1e-12);

    h = trace(s, {0.3, -5, 0.2}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 1);
    EXPECT_NEAR(h->t, 5.0, kTol);
    EXPECT_VEC_NEAR(h->p, Vec3(0.3, 0, 0.2), kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, -1, 0), kTol);
    // Planar cap (u,v): the distance from the centre (½,½) is ½·ρ/r.
    EXPECT_NEAR(glm::length(h->uv - Vec2(0.5)), 0.5 * std::hypot(0.3, 0.2) / 1.5, kTol);

    h = trace(s, {0.3, 5, 0.2}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 2);
    EXPECT_NEAR(h->t, 3.0, kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 1, 0), kTol);
    // The cap centre maps to (½,½).
    h = trace(s, {0, 5, 0}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_VEC_NEAR(Vec3(h->uv, 0), Vec3(0.5, 0.5, 0), kTol);
}

TEST(GeometryPrimitives, CylinderAlongAxisInsideAndMisses) {
    const Shape s = makeShape(CylinderDesc{{0, 0, 0}, {0, 2, 0}, 1.5});
    // Exactly along the axis, from outside and from inside.
    auto h = trace(s, {0, -5, 0}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 1);
    EXPECT_NEAR(h->t, 5.0, kTol);
    h = trace(s, {0, 1, 0}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 2);
    EXPECT_NEAR(h->t, 1.0, kTol);
    EXPECT_FALSE(trace(s, {2, -5, 0}, {0, 1, 0}));  // parallel to the axis, outside
    h = trace(s, {0, 1, 0}, {0, 0, 1});             // from inside through the side
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 1.5, kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), kTol);
    // Just outside the rim, above the top and beside the side.
    EXPECT_FALSE(trace(s, {5, 2.0001, 0}, {-1, 0, 0}));
    EXPECT_TRUE(trace(s, {5, 1.9999, 0}, {-1, 0, 0}));
    EXPECT_FALSE(trace(s, {0, 1, 1.5001}, {1, 0, 0}, 0.0));
    EXPECT_FALSE(trace(s, {5, 1, 0}, {-1, 0, 0}, 0.0, 3.4));
    // A slanted axis: a ray along a known normal to a known side point.
    const Vec3 base(1, 1, 1), top(2, 3, 4);
    const Shape slanted = makeShape(CylinderDesc{base, top, 0.5});
    const Vec3 axis = glm::normalize(top - base);
    const Vec3 perp = glm::normalize(glm::cross(axis, Vec3(1, 0, 0)));
    const Vec3 p = base + 0.3 * (top - base) + 0.5 * perp;
    h = trace(slanted, p + 3.0 * perp, -perp);
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 3.0, 1e-12);
    EXPECT_VEC_NEAR(h->n, perp, 1e-12);
    EXPECT_NEAR(h->uv.y, 0.3, 1e-12);
    h = trace(slanted, base - axis, axis);  // up the axis: base cap
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 1);
    EXPECT_VEC_NEAR(h->n, -axis, 1e-12);
    EXPECT_NEAR(h->t, 1.0, 1e-12);
}

TEST(GeometryPrimitives, FullCone) {
    // Apex at (0,0,2), base radius 1 at z = 0: the side is ρ = 1 − z/2.
    const Shape s = makeShape(ConeDesc{{0, 0, 0}, {0, 0, 2}, 1.0, 0.0});
    EXPECT_EQ(s.faceCount(), 2);
    auto h = trace(s, {5, 0, 1}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 4.5, kTol);
    EXPECT_VEC_NEAR(h->p, Vec3(0.5, 0, 1), kTol);
    // ∇(ρ − (1 − z/2)) = (1, 0, ½).
    EXPECT_VEC_NEAR(h->n, glm::normalize(Vec3(1, 0, 0.5)), kTol);
    EXPECT_NEAR(h->uv.y, 0.5, kTol);
    h = trace(s, {0.2, 0.1, -3}, {0, 0, 1});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 1);
    EXPECT_NEAR(h->t, 3.0, kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, -1), kTol);
    EXPECT_NEAR(glm::length(h->uv - Vec2(0.5)), 0.5 * std::hypot(0.2, 0.1), kTol);
    // Down the axis onto the apex: the side, never a cap there.
    h = trace(s, {0, 0, 5}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 3.0, 1e-9);
    EXPECT_FALSE(trace(s, {5, 0, 2.0001}, {-1, 0, 0}));   // just above the apex
    EXPECT_FALSE(trace(s, {5, 0, -0.0001}, {-1, 0, 0}));  // just below the base
    // Just outside the slanted side: the point (0.5, 0, 1) moved outward along the normal.
    const Vec3 n = glm::normalize(Vec3(1, 0, 0.5));
    const Vec3 t = glm::normalize(Vec3(-0.5, 0, 1));  // along the side line, in the xz plane
    EXPECT_FALSE(trace(s, Vec3(0.5, 0, 1) + 1e-4 * n - 5.0 * Vec3(0, 1, 0), {0, 1, 0}));
    EXPECT_TRUE(trace(s, Vec3(0.5, 0, 1) - 1e-4 * n - 5.0 * Vec3(0, 1, 0), {0, 1, 0}));
    // A line along a generator, just outside, cannot touch the cone.
    EXPECT_FALSE(trace(s, Vec3(0.5, 0, 1) + 1e-6 * n - 3.0 * t, t));
    // From inside: the exit.
    h = trace(s, {0, 0, 0.5}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 0.75, kTol);
    EXPECT_VEC_NEAR(h->n, glm::normalize(Vec3(0, 1, 0.5)), kTol);
}

// A line's hit on a quadric must not depend on where along the line its ray starts. From
// 10^5 away, b² − ac of a cone cancelled to 10^-6 of its size: the hit moved about 10^-6
// off the surface, as far as the shadow rays' epsilon, and base then shadowed the cone by
// itself (a far-eye render of shadows.json put pixels 62× over ε; attack_transformed.json
// 200×). The same line from 10 units away is the reference.
TEST(GeometryPrimitives, AHitFromFarAwayIsTheHitFromNearby) {
    const std::vector<Shape> shapes = {
        makeShape(ConeDesc{{0, 0, 0}, {0, 0, 2}, 1.0, 0.0}),
        makeShape(ConeDesc{{0.3, 1, -0.2}, {-0.4, 2.5, 0.5}, 0.8, 0.35}),
        makeShape(CylinderDesc{{0, -1, 0}, {0.2, 1, 0.1}, 0.5}),
        makeShape(SphereDesc{{0.5, -0.2, 0.1}, 0.7}),
    };
    std::uint64_t seed = 12345;
    auto uniform = [&] {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        return double(seed >> 11) / double(1ull << 53) * 2.0 - 1.0;
    };
    for (size_t k = 0; k < shapes.size(); ++k) {
        const Shape& s = shapes[k];
        const Bounds3 b = s.worldBounds();
        int hits = 0;
        double worst = 0.0;
        for (int i = 0; i < 2000; ++i) {
            Vec3 dir(uniform(), uniform(), uniform());
            if (glm::length(dir) < 0.1)
                continue;
            dir = glm::normalize(dir);
            const Vec3 aim =
                b.center() + 0.5 * b.diagonal() * Vec3(uniform(), uniform(), uniform());
            const auto near = trace(s, aim - 10.0 * dir, dir);
            const auto far = trace(s, aim - 1e5 * dir, dir);
            ASSERT_EQ(bool(near), bool(far)) << "shape " << k << ", ray " << i;
            if (!near)
                continue;
            ++hits;
            worst = std::max(worst, glm::length(far->p - near->p));
            EXPECT_EQ(far->face, near->face) << "shape " << k << ", ray " << i;
        }
        EXPECT_GT(hits, 300) << "shape " << k;
        // The far ray's own rounding: a few float steps of 10^5 in double, 10^-11 each.
        EXPECT_LT(worst, 1e-9) << "shape " << k;
    }
}

TEST(GeometryPrimitives, TruncatedCone) {
    // Axis +y from y = 1 to y = 3, radius 2 at the base and 1 at the top: ρ = 2 − (y−1)/2.
    const Shape s = makeShape(ConeDesc{{0, 1, 0}, {0, 3, 0}, 2.0, 1.0});
    EXPECT_EQ(s.faceCount(), 3);
    auto h = trace(s, {5, 2, 0}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 3.5, kTol);
    EXPECT_VEC_NEAR(h->n, glm::normalize(Vec3(1, 0.5, 0)), kTol);
    EXPECT_NEAR(h->uv.y, 0.5, kTol);
    h = trace(s, {0.5, -5, 0.5}, {0, 1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 1);
    EXPECT_NEAR(h->t, 6.0, kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, -1, 0), kTol);
    EXPECT_NEAR(glm::length(h->uv - Vec2(0.5)), 0.5 * std::sqrt(0.5) / 2.0, kTol);
    h = trace(s, {0.5, 10, 0.5}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 2);
    EXPECT_NEAR(h->t, 7.0, kTol);
    EXPECT_VEC_NEAR(h->p, Vec3(0.5, 3, 0.5), kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 1, 0), kTol);
    EXPECT_NEAR(glm::length(h->uv - Vec2(0.5)), 0.5 * std::sqrt(0.5) / 1.0, kTol);
    // Just outside the top rim; from inside out through the side.
    EXPECT_FALSE(trace(s, {5, 3.0001, 0}, {-1, 0, 0}));
    EXPECT_TRUE(trace(s, {5, 2.9999, 0}, {-1, 0, 0}));
    // Down past the top rim: the cap is missed, the side below it is hit.
    h = trace(s, {1.0001, 10, 0}, {0, -1, 0});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 7.0 + 2.0 * 1e-4, 1e-12);
    h = trace(s, {0, 2, 0}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_EQ(h->face, 0);
    EXPECT_NEAR(h->t, 1.5, kTol);
    EXPECT_VEC_NEAR(h->n, glm::normalize(Vec3(0, 0.5, -1)), kTol);
    // Wider at the top than at the base: ρ = 1 + (y−1)/2.
    const Shape flared = makeShape(ConeDesc{{0, 1, 0}, {0, 3, 0}, 1.0, 2.0});
    h = trace(flared, {5, 2, 0}, {-1, 0, 0});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.5, kTol);
    EXPECT_VEC_NEAR(h->n, glm::normalize(Vec3(1, -0.5, 0)), kTol);
}

TEST(GeometryPrimitives, Disk) {
    // Centre (1,1,1), normal +z (given with length 2), radius 2.
    const Shape s = makeShape(DiskDesc{{1, 1, 1}, {0, 0, 2}, 2.0});
    EXPECT_EQ(s.faceCount(), 1);
    EXPECT_FALSE(s.isSolid());
    auto h = trace(s, {1.5, 1, 5}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 4.0, kTol);
    EXPECT_EQ(h->face, 0);
    EXPECT_VEC_NEAR(h->p, Vec3(1.5, 1, 1), kTol);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), kTol);
    EXPECT_NEAR(glm::length(h->uv - Vec2(0.5)), 0.5 * 0.5 / 2.0, kTol);
    // From below: the normal is still the given one, not turned to the ray.
    h = trace(s, {1.5, 1, -5}, {0, 0, 1});
    ASSERT_TRUE(h);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), kTol);
    EXPECT_FALSE(trace(s, {3.001, 1, 5}, {0, 0, -1}));
    EXPECT_TRUE(trace(s, {2.999, 1, 5}, {0, 0, -1}));
    EXPECT_FALSE(trace(s, {1, 1, 5}, {1, 0, 0}));  // parallel to the plane
    EXPECT_FALSE(trace(s, {1.5, 1, 5}, {0, 0, -1}, 0.0, 3.9));
    EXPECT_FALSE(trace(s, {1.5, 1, 5}, {0, 0, -1}, 4.1));
    // A tilted disk: hit where the plane says.
    const Vec3 n = glm::normalize(Vec3(1, 2, 3));
    const Shape tilted = makeShape(DiskDesc{{0, 0, 0}, n, 1.0});
    h = trace(tilted, {0.1, 0.2, 5}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_NEAR(glm::dot(h->p, n), 0.0, 1e-12);
    EXPECT_NEAR(h->t, 5.0 + (0.1 * n.x + 0.2 * n.y) / n.z, 1e-12);
    EXPECT_VEC_NEAR(h->n, n, 1e-12);
}

TEST(GeometryPrimitives, Triangle) {
    const Shape s = makeShape(PolygonDesc{{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}});
    EXPECT_EQ(s.faceCount(), 1);
    auto h = trace(s, {0.5, 0.5, 3}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 3.0, kTol);
    EXPECT_EQ(h->face, 0);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, 1), kTol);  // counter-clockwise seen from +z
    // u along v0 → v1 (x), v perpendicular in the plane (y), each over [0, 2].
    EXPECT_NEAR(h->uv.x, 0.25, kTol);
    EXPECT_NEAR(h->uv.y, 0.25, kTol);
    EXPECT_FALSE(trace(s, {1.0005, 1.0005, 3}, {0, 0, -1}));  // beyond the hypotenuse
    EXPECT_TRUE(trace(s, {0.9995, 0.9995, 3}, {0, 0, -1}));
    EXPECT_FALSE(trace(s, {-0.0005, 1, 3}, {0, 0, -1}));
    EXPECT_FALSE(trace(s, {1, -0.0005, 3}, {0, 0, -1}));
    // The other winding flips the normal.
    const Shape back = makeShape(PolygonDesc{{{0, 0, 0}, {0, 2, 0}, {2, 0, 0}}});
    h = trace(back, {0.5, 0.5, 3}, {0, 0, -1});
    ASSERT_TRUE(h);
    EXPECT_VEC_NEAR(h->n, Vec3(0, 0, -1), kTol);
}

TEST(GeometryPrimitives, ConvexPentagonInATiltedPlane) {
    const Vec3 c(1, -2, 0.5);
    const Vec3 a = glm::normalize(Vec3(1, 1, 0)), b = glm::normalize(Vec3(-1, 1, 2));
    const Vec3 n = glm::cross(a, b);
    PolygonDesc desc;
    for (int k = 0; k < 5; ++k) {
        const double ang = 2.0 * std::numbers::pi * k / 5.0;
        desc.vertices.push_back(c + std::cos(ang) * a + std::sin(ang) * b);
    }
    const Shape s = makeShape(desc);
    // Expected (u,v): u along v0 → v1, v = n × u, over the vertices' extent.
    const Vec3 eu = glm::normalize(desc.vertices[1] - desc.vertices[0]);
    const Vec3 ev = glm::cross(n, eu);
    double ulo = kInfinity, uhi = -kInfinity, vlo = kInfinity, vhi = -kInfinity;
    for (const Vec3& v : desc.vertices) {
        ulo = std::min(ulo, glm::dot(v, eu));
        uhi = std::max(uhi, glm::dot(v, eu));
        vlo = std::min(vlo, glm::dot(v, ev));
        vhi = std::max(vhi, glm::dot(v, ev));
    }
    for (const Vec3& target : {c, c + 0.3 * a - 0.2 * b, c + 0.6 * desc.vertices[2] - 0.6 * c}) {
        const Vec3 dir = glm::normalize(Vec3(0.2, -0.1, 1.0) - 2.0 * n);
        auto h = trace(s, target - 4.0 * dir, dir);
        ASSERT_TRUE(h);
        EXPECT_NEAR(h->t, 4.0, 1e-12);
        EXPECT_VEC_NEAR(h->p, target, 1e-12);
        EXPECT_VEC_NEAR(h->n, n, 1e-12);
        EXPECT_NEAR(h->uv.x, (glm::dot(target, eu) - ulo) / (uhi - ulo), 1e-12);
        EXPECT_NEAR(h->uv.y, (glm::dot(target, ev) - vlo) / (vhi - vlo), 1e-12);
    }
    // Just outside and inside each edge, at its midpoint.
    for (int k = 0; k < 5; ++k) {
        const Vec3 mid = 0.5 * (desc.vertices[k] + desc.vertices[(k + 1) % 5]);
        const Vec3 out = glm::normalize(mid - c);
        EXPECT_FALSE(trace(s, mid + 1e-4 * out + n, -n)) << k;
        EXPECT_TRUE(trace(s, mid - 1e-4 * out + n, -n)) << k;
    }
}

TEST(GeometryPrimitives, RefusesDegenerateShapes) {
    EXPECT_THROW(makeShape(SphereDesc{{0, 0, 0}, 0.0}), Error);
    EXPECT_THROW(makeShape(SphereDesc{{0, 0, 0}, -1.0}), Error);
    EXPECT_THROW(makeShape(SphereDesc{{0, std::nan(""), 0}, 1.0}), Error);
    EXPECT_THROW(makeShape(BoxDesc{{0, 0, 0}, {1, 0, 1}}), Error);
    EXPECT_THROW(makeShape(BoxDesc{{0, 0, 0}, {1, -1, 1}}), Error);
    EXPECT_THROW(makeShape(CylinderDesc{{1, 1, 1}, {1, 1, 1}, 1.0}), Error);
    EXPECT_THROW(makeShape(CylinderDesc{{0, 0, 0}, {0, 1, 0}, 0.0}), Error);
    EXPECT_THROW(makeShape(ConeDesc{{0, 0, 0}, {0, 1, 0}, 1.0, -0.5}), Error);
    EXPECT_THROW(makeShape(ConeDesc{{0, 0, 0}, {0, 1, 0}, 0.0, 1.0}), Error);
    EXPECT_THROW(makeShape(ConeDesc{{0, 0, 0}, {0, 0, 0}, 1.0, 0.0}), Error);
    EXPECT_THROW(makeShape(DiskDesc{{0, 0, 0}, {0, 0, 0}, 1.0}), Error);
    EXPECT_THROW(makeShape(DiskDesc{{0, 0, 0}, {0, 1, 0}, 0.0}), Error);
    EXPECT_THROW(makeShape(PolygonDesc{{{0, 0, 0}, {1, 0, 0}}}), Error);
    EXPECT_THROW(makeShape(PolygonDesc{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}), Error);  // collinear
    EXPECT_THROW(makeShape(PolygonDesc{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5}}}),
                 Error);  // not planar
    EXPECT_THROW(makeShape(PolygonDesc{{{0, 0, 0}, {2, 0, 0}, {1, 0.2, 0}, {1, 2, 0}}}),
                 Error);  // not convex
    EXPECT_THROW(makeShape(PolygonDesc{{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}}}),
                 Error);  // repeated vertex
    PolygonDesc star;     // a pentagram turns the same way at every vertex but is not convex
    for (int k = 0; k < 5; ++k) {
        const double ang = 4.0 * std::numbers::pi * k / 5.0;
        star.vertices.push_back({std::cos(ang), std::sin(ang), 0.0});
    }
    EXPECT_THROW(makeShape(star), Error);
    EXPECT_THROW(makeShape(CsgDesc{}), Error);
    EXPECT_THROW(makeShape(GroupDesc{}), Error);
}

}  // namespace
}  // namespace irt
