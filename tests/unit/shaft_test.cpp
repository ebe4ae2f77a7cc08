// SPDX-License-Identifier: MIT
//
// Shaft tests: the containment contract (every point of every segment between the two
// boxes, and every box touching one, is reported) over seeded random trials at many scales
// and with degenerate boxes; exactness of the Haines & Wallace shape (a box clearly outside
// one coordinate-plane projection of the hull is culled); and tightness against the exact
// 3D convex hull, measured by a separating-axis reference and printed (the shaft is in
// fact that hull, up to its rounding slack).
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "interp/shaft.h"

namespace irt {
namespace {

struct Gen {
    std::mt19937_64 rng;
    explicit Gen(std::uint64_t seed) : rng(seed) {}

    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    bool chance(double p) { return uniform(0.0, 1.0) < p; }
    Vec3 vec(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }

    /// A box of size up to `size` around a point in [-range, range]³; each axis is flat
    /// with probability 0.2, and the whole box a point with probability 0.05.
    Bounds3 box(double range, double size) {
        const Vec3 c = vec(-range, range);
        if (chance(0.05))
            return {c, c};
        Vec3 half;
        for (int i = 0; i < 3; ++i) half[i] = chance(0.2) ? 0.0 : uniform(0.0, size);
        return {c - half, c + half};
    }

    /// A point of b, snapped to a face, edge or corner now and then.
    Vec3 pointIn(const Bounds3& b) {
        Vec3 p;
        for (int i = 0; i < 3; ++i) {
            const double r = uniform(0.0, 1.0);
            p[i] = r < 0.2 ? b.lo[i] : r < 0.4 ? b.hi[i] : uniform(b.lo[i], b.hi[i]);
        }
        return p;
    }

    Vec3 unit() {
        for (;;) {
            const Vec3 v = vec(-1.0, 1.0);
            const double l = glm::length(v);
            if (l > 0.1 && l <= 1.0)
                return v / l;
        }
    }
};

/// A point of the segment pa–pb, rounded but kept inside the segment's bounding box.
Vec3 onSegment(const Vec3& pa, const Vec3& pb, double t) {
    const Vec3 q = pa + t * (pb - pa);
    return glm::clamp(q, glm::min(pa, pb), glm::max(pa, pb));
}

/// Random scale and offset: boxes from 1e-3 to 1e3 in size, up to 1e5 sizes off-centre.
struct Frame {
    double scale;
    Vec3 offset;
    Bounds3 map(const Bounds3& b) const { return {offset + scale * b.lo, offset + scale * b.hi}; }
};

Frame randomFrame(Gen& g) {
    const double scale = std::pow(10.0, g.uniform(-3.0, 3.0));
    const double offset = g.chance(0.1) ? 1e5 : 100.0;
    return {scale, g.vec(-offset, offset) * scale};
}

std::array<Vec3, 8> corners(const Bounds3& b) {
    std::array<Vec3, 8> c;
    for (int i = 0; i < 8; ++i) c[i] = b.corner(i);
    return c;
}

/// Largest separation (gap / |axis|) of two point sets over the given axes; ≤ 0 means no
/// axis separates them.
template <std::size_t N, std::size_t M>
double maxGap(const std::array<Vec3, N>& p, const std::array<Vec3, M>& q,
              const std::vector<Vec3>& axes) {
    double best = -kInfinity;
    for (const Vec3& ax : axes) {
        const double len = glm::length(ax);
        if (!(len > 0.0))
            continue;
        double pLo = kInfinity, pHi = -kInfinity, qLo = kInfinity, qHi = -kInfinity;
        for (const Vec3& v : p) {
            const double d = glm::dot(ax, v);
            pLo = std::min(pLo, d);
            pHi = std::max(pHi, d);
        }
        for (const Vec3& v : q) {
            const double d = glm::dot(ax, v);
            qLo = std::min(qLo, d);
            qHi = std::max(qHi, d);
        }
        best = std::max(best, std::max(qLo - pHi, pLo - qHi) / len);
    }
    return best;
}

/// Exact separation of box from the convex hull of a and b (separating axis theorem:
/// coordinate axes, the normals of hull faces through corners of both boxes, and the cross
/// products of the hull's edges with the coordinate axes).
double hullGap3d(const Bounds3& a, const Bounds3& b, const Bounds3& box) {
    std::array<Vec3, 16> hull;
    for (int i = 0; i < 8; ++i) {
        hull[i] = a.corner(i);
        hull[8 + i] = b.corner(i);
    }
    std::vector<Vec3> axes = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 16; ++i)
        for (int j = i + 1; j < 16; ++j)
            for (int k = j + 1; k < 16; ++k) {
                const bool sameBox = (i < 8) == (j < 8) && (j < 8) == (k < 8);
                if (!sameBox)
                    axes.push_back(glm::cross(hull[j] - hull[i], hull[k] - hull[i]));
            }
    for (int i = 0; i < 8; ++i)
        for (int j = 8; j < 16; ++j)
            for (int k = 0; k < 3; ++k) {
                Vec3 e(0.0);
                e[k] = 1.0;
                axes.push_back(glm::cross(hull[j] - hull[i], e));
            }
    return maxGap(hull, corners(box), axes);
}

/// Separation of box from the Haines & Wallace shaft of a and b: the largest gap, over the
/// three coordinate planes, between box's projection and the 2D hull of a's and b's.
double projectedGap(const Bounds3& a, const Bounds3& b, const Bounds3& box) {
    double best = -kInfinity;
    for (int k = 0; k < 3; ++k) {
        // Points with their k coordinate zeroed: their hull is the projection.
        std::array<Vec3, 8> hull;
        std::array<Vec3, 4> rect;
        const int axis[2] = {(k + 1) % 3, (k + 2) % 3};
        for (int i = 0; i < 4; ++i) {
            Vec3 pa(0.0), pb(0.0), pr(0.0);
            for (int s = 0; s < 2; ++s) {
                const int x = axis[s];
                const bool hi = i & (1 << s);
                pa[x] = hi ? a.hi[x] : a.lo[x];
                pb[x] = hi ? b.hi[x] : b.lo[x];
                pr[x] = hi ? box.hi[x] : box.lo[x];
            }
            hull[i] = pa;
            hull[4 + i] = pb;
            rect[i] = pr;
        }
        Vec3 ek(0.0);
        ek[k] = 1.0;
        std::vector<Vec3> axes;
        for (int i = 0; i < 3; ++i)
            if (i != k) {
                Vec3 e(0.0);
                e[i] = 1.0;
                axes.push_back(e);
            }
        for (int i = 0; i < 4; ++i)
            for (int j = 4; j < 8; ++j) axes.push_back(glm::cross(hull[j] - hull[i], ek));
        best = std::max(best, maxGap(hull, rect, axes));
    }
    return best;
}

Bounds3 boxAround(Gen& g, const Vec3& q, double size) {
    Vec3 lo = q, hi = q;
    for (int i = 0; i < 3; ++i) {
        if (!g.chance(0.3))
            lo[i] -= g.uniform(0.0, size);
        if (!g.chance(0.3))
            hi[i] += g.uniform(0.0, size);
    }
    return {lo, hi};
}

TEST(Shaft, EverySegmentPointIsInside) {
    Gen g(20240611);
    constexpr int kTrials = 200000;
    for (int trial = 0; trial < kTrials; ++trial) {
        const Frame f = randomFrame(g);
        const Bounds3 a = f.map(g.box(10.0, g.chance(0.5) ? 0.1 : 4.0));
        const Bounds3 b = f.map(g.box(10.0, g.chance(0.5) ? 0.1 : 4.0));
        const Shaft shaft = Shaft::between(a, b);
        const double r = g.uniform(0.0, 1.0);
        const double t = r < 0.1 ? 0.0 : r < 0.2 ? 1.0 : g.uniform(0.0, 1.0);
        const Vec3 q = onSegment(g.pointIn(a), g.pointIn(b), t);
        ASSERT_TRUE(shaft.mayContain(q)) << "trial " << trial;
        const Bounds3 box = boxAround(g, q, f.scale * g.uniform(0.0, 2.0));
        ASSERT_TRUE(shaft.mayIntersect(box)) << "trial " << trial;
        // The same shaft built the other way round.
        ASSERT_TRUE(Shaft::between(b, a).mayIntersect(box)) << "trial " << trial;
    }
}

TEST(Shaft, TowardsPointContainsEverySegment) {
    Gen g(7);
    for (int trial = 0; trial < 100000; ++trial) {
        const Frame f = randomFrame(g);
        const Bounds3 a = f.map(g.box(10.0, 3.0));
        const Vec3 p = f.offset + f.scale * g.vec(-15.0, 15.0);
        const Shaft shaft = Shaft::towardsPoint(a, p);
        const Vec3 q = onSegment(g.pointIn(a), p, g.chance(0.1) ? 1.0 : g.uniform(0.0, 1.0));
        ASSERT_TRUE(shaft.mayContain(q)) << "trial " << trial;
        ASSERT_TRUE(shaft.mayIntersect(boxAround(g, q, f.scale))) << "trial " << trial;
    }
}

TEST(Shaft, AlongDirectionContainsTheSweep) {
    Gen g(99);
    int inside = 0;
    for (int trial = 0; trial < 200000; ++trial) {
        const Frame f = randomFrame(g);
        const Bounds3 clip = f.map(g.box(2.0, 10.0));
        const Bounds3 a = f.map(g.box(10.0, 2.0));
        const Vec3 u = g.chance(0.1) ? Vec3(0.0, 1.0, 0.0) : g.unit();  // axis-aligned too
        const Shaft shaft = Shaft::alongDirection(a, u, clip);
        Bounds3 region = a;
        region.extend(clip);
        const Vec3 x = g.pointIn(a);
        const double s = g.uniform(0.0, 1.5) * glm::length(region.diagonal());
        Vec3 y = x + s * u;
        if (!region.contains(y))
            continue;
        ++inside;
        ASSERT_TRUE(shaft.mayContain(y)) << "trial " << trial;
        ASSERT_TRUE(shaft.mayIntersect(boxAround(g, y, f.scale))) << "trial " << trial;
        // Behind a by more than its size: outside the sweep, and the shaft (which is
        // exact for a box swept along a segment) culls it.
        const double back = glm::length(a.diagonal()) + f.scale;
        const Vec3 behind = a.center() - back * u;
        const Bounds3 small(behind - 0.01 * f.scale, behind + 0.01 * f.scale);
        ASSERT_FALSE(shaft.mayIntersect(small)) << "trial " << trial;
    }
    EXPECT_GT(inside, 20000);
}

TEST(Shaft, HandPickedCases) {
    const Bounds3 a({0, 0, 0}, {1, 1, 1});
    const Bounds3 b({10, 10, 10}, {11, 11, 11});
    const Shaft s = Shaft::between(a, b);
    EXPECT_EQ(s.planeCount(), 6);  // two per pair of axes
    EXPECT_TRUE(s.mayContain({5.5, 5.5, 5.5}));
    EXPECT_TRUE(s.mayIntersect(Bounds3({5, 5, 5}, {6, 6, 6})));
    // Inside the bounding box, outside the hull.
    EXPECT_FALSE(s.mayIntersect(Bounds3({10, 0, 0}, {11, 1, 1})));
    EXPECT_FALSE(s.mayIntersect(Bounds3({0, 10, 0}, {1, 11, 1})));
    EXPECT_FALSE(s.mayIntersect(Bounds3({5, 0, 5}, {6, 1, 6})));
    // Touching a hull face exactly: the face through (1,0,·) and (11,10,·), x − y = 1.
    EXPECT_TRUE(s.mayIntersect(Bounds3({6, 4, 5}, {7, 5, 5})));
    EXPECT_FALSE(s.mayIntersect(Bounds3({6, 4.9999, 5}, {6, 4.9999, 5})));
    EXPECT_TRUE(s.mayContain({6, 5, 5}));
    EXPECT_FALSE(s.mayContain({6.001, 5, 5}));
    // Outside the bounding box.
    EXPECT_FALSE(s.mayIntersect(Bounds3({12, 5, 5}, {13, 6, 6})));
    EXPECT_TRUE(s.mayIntersect(Bounds3({11, 11, 11}, {13, 13, 13})));  // touching a corner

    // Nested boxes: the hull is the outer box, no planes.
    const Shaft nested =
        Shaft::between(Bounds3({0, 0, 0}, {4, 4, 4}), Bounds3({1, 1, 1}, {2, 2, 2}));
    EXPECT_EQ(nested.planeCount(), 0);
    EXPECT_TRUE(nested.mayIntersect(Bounds3({3.5, 3.5, 3.5}, {5, 5, 5})));
}

TEST(Shaft, DegenerateRegions) {
    // A flat region of hit points (a face of zero thickness) towards a point light.
    const Bounds3 flat({0, 0, 0}, {1, 1, 0});
    const Shaft s = Shaft::towardsPoint(flat, {0.5, 0.5, 10});
    EXPECT_TRUE(s.mayContain({0.5, 0.5, 5}));
    EXPECT_TRUE(s.mayContain({0, 0, 0}));
    EXPECT_TRUE(s.mayContain({0.25, 0.25, 5}));  // on the edge of the pyramid
    EXPECT_FALSE(s.mayContain({0.2, 0.5, 5}));
    EXPECT_FALSE(s.mayIntersect(Bounds3({0.9, 0.9, 8}, {1, 1, 9})));
    EXPECT_TRUE(s.mayIntersect(Bounds3({0.5, 0.5, 10}, {0.5, 0.5, 10})));

    // Two points: the shaft is the segment.
    const Shaft seg = Shaft::between(Bounds3({0, 0, 0}, {0, 0, 0}), Bounds3({1, 2, 3}, {1, 2, 3}));
    EXPECT_TRUE(seg.mayContain({0.5, 1.0, 1.5}));
    EXPECT_FALSE(seg.mayContain({0.5, 1.1, 1.5}));
    EXPECT_TRUE(seg.mayIntersect(Bounds3({0.4, 0.9, 1.4}, {0.6, 1.1, 1.6})));

    // The same point twice.
    const Shaft pt = Shaft::between(Bounds3({1, 1, 1}, {1, 1, 1}), Bounds3({1, 1, 1}, {1, 1, 1}));
    EXPECT_TRUE(pt.mayContain({1, 1, 1}));
    EXPECT_FALSE(pt.mayContain({1, 1, 1.0001}));

    // Empty boxes: an empty shaft reports nothing; an empty box is never reported.
    EXPECT_FALSE(Shaft().mayIntersect(Bounds3({-1e9, -1e9, -1e9}, {1e9, 1e9, 1e9})));
    EXPECT_TRUE(Shaft::between(Bounds3(), flat).mayContain({0.5, 0.5, 0}));
    EXPECT_FALSE(Shaft::between(Bounds3(), flat).mayContain({0.5, 0.5, 1}));
    Bounds3 oddEmpty;
    oddEmpty.lo = {1, 0, 0};
    oddEmpty.hi = {0, 1, 1};
    EXPECT_TRUE(Shaft::between(oddEmpty, Bounds3()).isEmpty());
    EXPECT_FALSE(s.mayIntersect(oddEmpty));

    // Directional light along an axis from a flat region.
    const Bounds3 clip({-5, -5, -5}, {5, 5, 5});
    const Shaft d = Shaft::alongDirection(flat, {0, 0, 1}, clip);
    EXPECT_TRUE(d.mayContain({0.5, 0.5, 4.9}));
    EXPECT_FALSE(d.mayContain({1.5, 0.5, 4.9}));
    EXPECT_FALSE(d.mayContain({0.5, 0.5, -0.1}));
    EXPECT_LE(d.bounds().hi.z, 5.0);
}

TEST(Shaft, ExactlyTheProjectedHullsAndTightness) {
    // The Haines & Wallace shaft is the intersection of the three prisms over the 2D hulls
    // of the coordinate-plane projections: a box clearly outside one of them must be
    // culled, one inside all of them reported. Against the exact 3D hull, count how often
    // a box that misses it is still reported.
    Gen g(4242);
    constexpr int kTrials = 20000;
    int disjoint = 0, falsePositive = 0, projDisjoint = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
        // Boxes of very different sizes give the hull faces that are not axis-parallel.
        const Bounds3 a = g.box(10.0, g.uniform(0.0, 6.0));
        const Bounds3 b = g.box(10.0, g.uniform(0.0, 0.5));
        const Shaft shaft = Shaft::between(a, b);
        Bounds3 around = a;
        around.extend(b);
        const double diag = glm::length(around.diagonal());
        // Near the hull: a point of a segment pushed out a little in a random direction.
        const Vec3 q = onSegment(g.pointIn(a), g.pointIn(b), g.uniform(0.0, 1.0));
        const Vec3 c = q + g.uniform(0.0, 0.3) * diag * g.unit();
        const Bounds3 box = boxAround(g, c, g.uniform(0.0, 0.1) * diag);
        const bool reported = shaft.mayIntersect(box);
        const double scale = 1e-9 * (1.0 + diag);

        const double pGap = projectedGap(a, b, box);
        if (pGap > scale) {
            ASSERT_FALSE(reported) << "trial " << trial << " projected gap " << pGap;
            ++projDisjoint;
        } else if (pGap <= 0.0) {
            ASSERT_TRUE(reported) << "trial " << trial;
        }
        const double gap = hullGap3d(a, b, box);
        if (gap <= 0.0) {
            ASSERT_TRUE(reported) << "trial " << trial << " exact hull gap " << gap;
        } else {
            ++disjoint;
            falsePositive += reported;
        }
    }
    const double rate = double(falsePositive) / std::max(disjoint, 1);
    std::printf(
        "[ shaft tightness ] %d of %d boxes missing the exact hull reported (%.2f%%); "
        "%d culled by a projection\n",
        falsePositive, disjoint, 100.0 * rate, projDisjoint);
    EXPECT_GT(disjoint, kTrials / 10);
    // The shaft is the exact hull up to its 1e-11 slack, so a random box that misses the
    // hull is reported only if it comes within that slack of it.
    EXPECT_LT(rate, 1e-3);
}

}  // namespace
}  // namespace irt
