// SPDX-License-Identifier: MIT
//
// Randomised property tests (fixed seeds, about 10⁵ rays in all) of every primitive under
// random placements, against the independent references of geometry_reference.h:
// - rays aimed from outside at a random surface point hit exactly that point, on its face,
//   with its normal (a convex solid cannot be hit nearer along such a ray);
// - random rays: every hit lies on the surface, and no point of the ray before the hit is
//   inside the solid (sampled densely); a reported miss has no inside point either;
// - rays from inside leave through the surface with an outward normal;
// - boxes against a slab method and spheres against the closed form in long double.
#include <cmath>

#include "geometry_reference.h"

namespace irt {
namespace {

using test::trace;
using test::uniform;
using test::uniformVec;
using test::unitVec;

constexpr int kPlacements = 40;
constexpr int kRaysPerPlacement = 100;

TEST(GeometryProperty, AimedRaysHitTheirTarget) {
    std::mt19937_64 rng(1234);
    for (int kind = 0; kind < 6; ++kind) {
        for (int i = 0; i < kPlacements; ++i) {
            const test::Reference ref(test::randomShape(rng, kind), test::randomPlacement(rng));
            const Shape shape = ref.shape();
            const double scale = ref.worldScale();
            for (int j = 0; j < kRaysPerPlacement; ++j) {
                const test::SurfaceSample s = ref.sample(rng);
                Vec3 w = unitVec(rng);
                const double cosine = glm::dot(w, s.n);
                if (std::abs(cosine) < 0.1)
                    continue;  // leave grazing rays to other tests
                if (ref.solid() && cosine < 0.0)
                    w = -w;
                const double dist = uniform(rng, 0.1, 10.0) * scale;
                const double speed = uniform(rng, 0.1, 10.0);  // |dir| != 1
                auto h = trace(shape, s.p + dist * w, -speed * w);
                ASSERT_TRUE(h) << "kind " << kind;
                EXPECT_NEAR(h->t * speed, dist, 1e-9 * scale) << kind;
                EXPECT_VEC_NEAR(h->p, s.p, 1e-9 * scale);
                EXPECT_EQ(h->face, s.face) << kind;
                EXPECT_VEC_NEAR(h->n, s.n, 1e-7);
                EXPECT_GE(h->uv.x, 0.0);
                EXPECT_LE(h->uv.x, 1.0);
                EXPECT_GE(h->uv.y, 0.0);
                EXPECT_LE(h->uv.y, 1.0);
            }
        }
    }
}

TEST(GeometryProperty, RandomRaysFindTheNearestSurfacePoint) {
    std::mt19937_64 rng(99);
    constexpr int kSamples = 64;
    for (int kind = 0; kind < 4; ++kind) {  // the solids
        int hits = 0, rays = 0;
        for (int i = 0; i < kPlacements; ++i) {
            const test::Reference ref(test::randomShape(rng, kind), test::randomPlacement(rng));
            const Shape shape = ref.shape();
            const Bounds3 b = shape.worldBounds();
            const double scale = glm::length(b.diagonal());
            const double tol = 1e-9 * scale;
            for (int j = 0; j < kRaysPerPlacement; ++j) {
                Vec3 origin;
                do {
                    origin = b.center() + scale * uniformVec(rng, -1.5, 1.5);
                } while (ref.implicit(origin) < 1e-3);
                const Vec3 target = b.lo + b.diagonal() * uniformVec(rng, -0.1, 1.1);
                const Vec3 dir = (target - origin) * uniform(rng, 0.2, 5.0);
                auto h = trace(shape, origin, dir);
                ++rays;
                hits += h ? 1 : 0;
                // Object units are within a factor 1/0.3 of world units here.
                const double objTol = 10.0 * tol;
                const double tEnd =
                    h ? h->t : 4.0 * glm::length(target - origin) / glm::length(dir);
                if (h) {
                    EXPECT_NEAR(ref.implicit(h->p), 0.0, objTol) << kind;
                    EXPECT_LE(glm::dot(h->n, dir), 1e-9 * glm::length(dir)) << kind;  // entering
                }
                for (int k = 0; k < kSamples; ++k) {
                    const double t = tEnd * (k + 0.5) / kSamples;
                    EXPECT_GT(ref.implicit(origin + t * dir), -objTol)
                        << "kind " << kind << (h ? ": missed a nearer hit" : ": missed a hit");
                }
                // span() agrees: the hit is its entry, or no span at all.
                SolidSpan span;
                const bool spans = shape.span({origin, dir}, &span);
                if (h) {
                    ASSERT_TRUE(spans);
                    EXPECT_EQ(span.t0, h->t);
                    EXPECT_EQ(span.face0, h->face);
                    EXPECT_LE(span.t0, span.t1);
                } else if (spans) {
                    EXPECT_LE(span.t1, 0.0);  // the line's span lies behind the origin
                }
            }
        }
        // Both outcomes are exercised.
        EXPECT_GT(hits, rays / 5) << kind;
        EXPECT_GT(rays - hits, rays / 10) << kind;
    }
}

TEST(GeometryProperty, RaysFromInsideLeave) {
    std::mt19937_64 rng(4242);
    for (int kind = 0; kind < 4; ++kind) {
        for (int i = 0; i < kPlacements; ++i) {
            const test::Reference ref(test::randomShape(rng, kind), test::randomPlacement(rng));
            const Shape shape = ref.shape();
            const Bounds3 b = shape.worldBounds();
            const double scale = glm::length(b.diagonal());
            for (int j = 0; j < kRaysPerPlacement / 2; ++j) {
                Vec3 origin;
                do {
                    origin = b.lo + b.diagonal() * uniformVec(rng, 0.0, 1.0);
                } while (ref.implicit(origin) > -1e-3);
                const Vec3 dir = unitVec(rng) * uniform(rng, 0.2, 5.0);
                auto h = trace(shape, origin, dir);
                ASSERT_TRUE(h) << kind;
                EXPECT_NEAR(ref.implicit(h->p), 0.0, 1e-8 * scale) << kind;
                EXPECT_GE(glm::dot(h->n, dir), -1e-9 * glm::length(dir)) << kind;  // leaving
                for (int k = 0; k < 16; ++k)
                    EXPECT_LT(ref.implicit(origin + h->t * (k + 0.5) / 16.0 * dir), 1e-8 * scale);
            }
        }
    }
}

TEST(GeometryProperty, BoxAgainstSlabs) {
    std::mt19937_64 rng(77);
    int compared = 0, hits = 0;
    for (int i = 0; i < 200; ++i) {
        const test::Reference ref(test::randomShape(rng, 1), test::randomPlacement(rng));
        const Shape shape = ref.shape();
        const BoxDesc box = std::get<BoxDesc>(ref.desc());
        const Bounds3 wb = shape.worldBounds();
        const double scale = glm::length(wb.diagonal());
        for (int j = 0; j < 100; ++j) {
            const Vec3 origin = wb.center() + scale * uniformVec(rng, -1.5, 1.5);
            const Vec3 dir = (wb.lo + wb.diagonal() * uniformVec(rng, 0.0, 1.0) - origin);
            // The slab method in object space.
            const Vec3 o = Vec3(ref.inverseMatrix() * glm::dvec4(origin, 1.0));
            const Vec3 d = glm::dmat3(ref.inverseMatrix()) * dir;
            double tNear = -kInfinity, tFar = kInfinity;
            int faceNear = -1, faceFar = -1;
            for (int a = 0; a < 3; ++a) {
                const double t1 = (box.min[a] - o[a]) / d[a], t2 = (box.max[a] - o[a]) / d[a];
                const double lo = std::min(t1, t2), hi = std::max(t1, t2);
                if (lo > tNear) {
                    tNear = lo;
                    faceNear = 2 * a + (t1 < t2 ? 0 : 1);
                }
                if (hi < tFar) {
                    tFar = hi;
                    faceFar = 2 * a + (t1 < t2 ? 1 : 0);
                }
            }
            const bool expectHit = tNear <= tFar && tFar > 0.0;
            SurfaceHit hit;
            const bool got = shape.intersect({origin, dir}, 0.0, kInfinity, &hit);
            if (std::abs(tFar - tNear) < 1e-9 || std::abs(tNear) < 1e-9)
                continue;  // grazing
            ASSERT_EQ(got, expectHit);
            ++compared;
            if (!got)
                continue;
            ++hits;
            const double t = tNear > 0.0 ? tNear : tFar;
            EXPECT_NEAR(hit.t, t, 1e-12 * (1.0 + t));
            EXPECT_EQ(hit.face, tNear > 0.0 ? faceNear : faceFar);
        }
    }
    EXPECT_GT(compared, 19000);
    EXPECT_GT(hits, compared / 5);
    EXPECT_GT(compared - hits, compared / 10);
}

TEST(GeometryProperty, SphereAgainstClosedForm) {
    std::mt19937_64 rng(78);
    int compared = 0, hits = 0;
    for (int i = 0; i < 200; ++i) {
        const test::Reference ref(test::randomShape(rng, 0), test::randomPlacement(rng));
        const Shape shape = ref.shape();
        const SphereDesc sd = std::get<SphereDesc>(ref.desc());
        const Bounds3 wb = shape.worldBounds();
        const double scale = glm::length(wb.diagonal());
        for (int j = 0; j < 100; ++j) {
            const Vec3 origin = wb.center() + scale * uniformVec(rng, -1.5, 1.5);
            const Vec3 dir = (wb.lo + wb.diagonal() * uniformVec(rng, 0.0, 1.0) - origin);
            const Vec3 o = Vec3(ref.inverseMatrix() * glm::dvec4(origin, 1.0)) - sd.center;
            const Vec3 d = glm::dmat3(ref.inverseMatrix()) * dir;
            // |o + t·d|² = r², in long double.
            using L = long double;
            const L a = L(d.x) * d.x + L(d.y) * d.y + L(d.z) * d.z;
            const L bh = L(o.x) * d.x + L(o.y) * d.y + L(o.z) * d.z;
            const L c = L(o.x) * o.x + L(o.y) * o.y + L(o.z) * o.z - L(sd.radius) * sd.radius;
            const L disc = bh * bh - a * c;
            SurfaceHit hit;
            const bool got = shape.intersect({origin, dir}, 0.0, kInfinity, &hit);
            if (std::abs(disc) < 1e-9L * a)
                continue;  // grazing
            ++compared;
            if (disc < 0) {
                EXPECT_FALSE(got);
                continue;
            }
            const L t0 = (-bh - std::sqrt(disc)) / a, t1 = (-bh + std::sqrt(disc)) / a;
            const bool expectHit = t1 > 0;
            ASSERT_EQ(got, expectHit);
            if (!got)
                continue;
            ++hits;
            const double t = static_cast<double>(t0 > 0 ? t0 : t1);
            EXPECT_NEAR(hit.t, t, 1e-11 * (1.0 + t));
        }
    }
    EXPECT_GT(compared, 19000);
    EXPECT_GT(hits, compared / 5);
    EXPECT_GT(compared - hits, compared / 10);
}

TEST(GeometryProperty, FlatShapesAgainstThePlane) {
    std::mt19937_64 rng(79);
    for (int kind = 4; kind < 6; ++kind) {
        int compared = 0, hits = 0;
        for (int i = 0; i < 100; ++i) {
            const test::Reference ref(test::randomShape(rng, kind), test::randomPlacement(rng));
            const Shape shape = ref.shape();
            const Bounds3 wb = shape.worldBounds();
            const double scale = glm::length(wb.diagonal());
            // The plane in world space: a surface point and its normal.
            const test::SurfaceSample s = ref.sample(rng);
            for (int j = 0; j < 200; ++j) {
                const Vec3 origin = wb.center() + scale * uniformVec(rng, -1.5, 1.5);
                const Vec3 dir = (wb.lo + wb.diagonal() * uniformVec(rng, -0.2, 1.2) - origin);
                const double denom = glm::dot(dir, s.n);
                if (std::abs(denom) < 1e-6 * glm::length(dir))
                    continue;
                const double t = glm::dot(s.p - origin, s.n) / denom;
                SurfaceHit hit;
                const bool got = shape.intersect({origin, dir}, 0.0, kInfinity, &hit);
                if (t <= 0.0) {
                    EXPECT_FALSE(got);
                    continue;
                }
                // Inside the shape, judged in object space (∞ outside); skip the rim.
                const Vec3 p = origin + t * dir;
                const bool inside = ref.implicit(p) < 1e-9 * scale;
                const Vec3 nudge = 1e-7 * scale * glm::normalize(glm::cross(s.n, unitVec(rng)));
                if (inside != (ref.implicit(p + nudge) < 1e-9 * scale) ||
                    inside != (ref.implicit(p - nudge) < 1e-9 * scale))
                    continue;
                ASSERT_EQ(got, inside) << kind;
                ++compared;
                hits += got ? 1 : 0;
                if (got) {
                    EXPECT_NEAR(hit.t, t, 1e-9 * (1.0 + t));
                    shape.finishHit({origin, dir}, &hit);
                    EXPECT_VEC_NEAR(hit.n, s.n, 1e-9);  // as given, whichever side the ray is on
                }
            }
        }
        EXPECT_GT(compared, 10000) << kind;
        EXPECT_GT(hits, compared / 5) << kind;
        EXPECT_GT(compared - hits, compared / 10) << kind;
    }
}

}  // namespace
}  // namespace irt
