// SPDX-License-Identifier: MIT
//
// Face pairs and ray coordinates (SPEC 2): the layout of the six pairs, thickening of flat
// boxes, exact round trips ray → (a, b, c, d) → ray on random and adversarial rays (near
// 45°, near-axial, grazing the face planes), checked against long double, and the SPEC 2
// guarantee: a ray that hits the box crosses both faces of its dominant pair inside them.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "linetree/face_pair.h"
#include "util/error.h"

namespace irt {
namespace {

using LD = long double;

class Rng {
public:
    explicit Rng(std::uint64_t seed) : gen_(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(gen_);
    }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
    Vec3 unitVector() {
        std::normal_distribution<double> n;
        Vec3 d;
        do {
            d = {n(gen_), n(gen_), n(gen_)};
        } while (glm::length(d) < 1e-3);
        return glm::normalize(d);
    }
    Vec3 inBox(const Bounds3& b) {
        return {uniform(b.lo.x, b.hi.x), uniform(b.lo.y, b.hi.y), uniform(b.lo.z, b.hi.z)};
    }
    /// A box of random position and size, sometimes very flat or thin.
    Bounds3 box() {
        Vec3 c{uniform(-50, 50), uniform(-50, 50), uniform(-50, 50)};
        Vec3 h;
        for (int i = 0; i < 3; ++i) h[i] = std::pow(10.0, uniform(-3, 1));
        if (integer(0, 3) == 0)
            h[integer(0, 2)] = 0;  // a disk or a polygon
        return {c - h, c + h};
    }

private:
    std::mt19937_64 gen_;
};

double maxAbs(const Vec3& v) {
    return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

/// Checks that x are the coordinates of the line of `ray` in `fp` and that fromCoords(x)
/// is that line, to `rel` relative to the magnitudes involved.
void expectSameLine(const FacePair& fp, const Ray& ray, const RayCoords& x, double rel = 1e-12) {
    const int k = fp.axis, u = fp.u, v = fp.v;
    // The exact intercepts, in long double.
    const LD ok = ray.origin[k], dk = ray.dir[k];
    const LD tf = (LD(fp.front) - ok) / dk, tb = (LD(fp.back) - ok) / dk;
    const LD exact[4] = {ray.origin[u] + tf * ray.dir[u], ray.origin[v] + tf * ray.dir[v],
                         ray.origin[u] + tb * ray.dir[u], ray.origin[v] + tb * ray.dir[v]};
    double scale = std::max(1.0, maxAbs(ray.origin));
    for (double c : x) scale = std::max(scale, std::abs(c));
    const double tol = rel * scale;
    for (int i = 0; i < 4; ++i)
        ASSERT_NEAR(double(LD(x[i]) - exact[i]), 0.0, tol) << "coordinate " << i;

    const Ray back = fromCoords(fp, x);
    ASSERT_EQ(back.origin[k], fp.front);
    ASSERT_EQ(back.dir[k], fp.back - fp.front);
    ASSERT_EQ(back.origin[u], x[0]);
    ASSERT_EQ(back.origin[v], x[1]);
    // Both plane points of the recovered ray lie on the original line ...
    const Vec3 dirUnit = glm::normalize(ray.dir);
    for (const Vec3& p : {back.origin, back.at(1.0)}) {
        const Vec3 w = p - ray.origin;
        const Vec3 off = w - glm::dot(w, dirUnit) * dirUnit;
        ASSERT_LE(glm::length(off), 4 * tol);
    }
    // ... its direction is parallel to the original one and points along the pair's sign.
    const Vec3 backUnit = glm::normalize(back.dir);
    // (The plane points are known to tol, so the direction to 2·tol over their distance.)
    ASSERT_LE(glm::length(glm::cross(dirUnit, backUnit)), 4 * tol / glm::length(back.dir) + rel);
    ASSERT_GT(back.dir[k] * fp.sign, 0.0);
    // And the recovered ray has the same coordinates.
    const RayCoords again = toCoords(fp, back);
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(again[i], x[i], 2 * tol);
}

TEST(FacePair, IndexIsDominantComponentAndSign) {
    EXPECT_EQ(facePairIndex({1, 0, 0}), 0);
    EXPECT_EQ(facePairIndex({-1, 0.5, 0.5}), 1);
    EXPECT_EQ(facePairIndex({0.1, 0.9, -0.2}), 2);
    EXPECT_EQ(facePairIndex({0.1, -0.9, 0.2}), 3);
    EXPECT_EQ(facePairIndex({0.1, 0.2, 0.3}), 4);
    EXPECT_EQ(facePairIndex({0.1, 0.2, -0.3}), 5);
    // Ties go to the lowest axis.
    EXPECT_EQ(facePairIndex({1, 1, 1}), 0);
    EXPECT_EQ(facePairIndex({-1, 1, -1}), 1);
    EXPECT_EQ(facePairIndex({0.5, -1, 1}), 3);
    EXPECT_EQ(facePairIndex({0, 0, 0}), 0);
    // A component that barely wins.
    EXPECT_EQ(facePairIndex({1, std::nextafter(1.0, 2.0), 1}), 2);
    EXPECT_EQ(facePairIndex({-std::nextafter(1.0, 2.0), 1, -1}), 1);
}

TEST(FacePair, LayoutOfTheSixPairs) {
    const Bounds3 box({-1, 2, 10}, {3, 2.5, 16});
    const auto pairs = makeFacePairs(box, 1e-6);
    const double scale = 16;
    for (int i = 0; i < 6; ++i) {
        const FacePair& fp = pairs[i];
        EXPECT_EQ(fp.index, i);
        EXPECT_EQ(fp.axis, i / 2);
        EXPECT_EQ(fp.sign, i % 2 ? -1 : 1);
        EXPECT_EQ(fp.u, (fp.axis + 1) % 3);
        EXPECT_EQ(fp.v, (fp.axis + 2) % 3);
        EXPECT_EQ(fp.front, fp.sign > 0 ? box.lo[fp.axis] : box.hi[fp.axis]);
        EXPECT_EQ(fp.back, fp.sign > 0 ? box.hi[fp.axis] : box.lo[fp.axis]);
        const double d = std::abs(fp.back - fp.front);
        const int t[2] = {fp.u, fp.v};
        for (int face = 0; face < 2; ++face)
            for (int j = 0; j < 2; ++j) {
                // Expanded by D, rounded outward by no more than 2^-30 of the scale.
                EXPECT_LE(fp.lo[2 * face + j], box.lo[t[j]] - d);
                EXPECT_GE(fp.lo[2 * face + j], box.lo[t[j]] - d - 1e-9 * scale);
                EXPECT_GE(fp.hi[2 * face + j], box.hi[t[j]] + d);
                EXPECT_LE(fp.hi[2 * face + j], box.hi[t[j]] + d + 1e-9 * scale);
            }
        // Front and back faces have the same extents.
        EXPECT_EQ(fp.lo[0], fp.lo[2]);
        EXPECT_EQ(fp.hi[1], fp.hi[3]);
    }
    // +z: front z = 10, back z = 16, D = 6: u = x in [-7, 9], v = y in [-4, 8.5].
    EXPECT_NEAR(pairs[4].lo[0], -7, 1e-7);
    EXPECT_NEAR(pairs[4].hi[1], 8.5, 1e-7);
    EXPECT_EQ(pairs[5].front, 16);
    EXPECT_EQ(pairs[5].back, 10);
}

TEST(FacePair, FlatBoxIsThickenedCentred) {
    // A disk in the plane z = 2.
    const Bounds3 disk({-1, -1, 2}, {1, 1, 2});
    const double t = 1e-4;
    const auto pairs = makeFacePairs(disk, t);
    EXPECT_DOUBLE_EQ(pairs[4].front, 2 - t / 2);
    EXPECT_DOUBLE_EQ(pairs[4].back, 2 + t / 2);
    EXPECT_DOUBLE_EQ(pairs[5].front, 2 + t / 2);
    EXPECT_LT(pairs[4].front, pairs[4].back);
    // The z pairs expand by the (thickened) distance only.
    EXPECT_NEAR(pairs[4].lo[0], -1 - t, 1e-8);
    // The x pair's v axis is z: the thickened slab, expanded by D = 2.
    EXPECT_NEAR(pairs[0].lo[1], 2 - t / 2 - 2, 1e-8);
    EXPECT_NEAR(pairs[0].hi[1], 2 + t / 2 + 2, 1e-8);
    // A box already thicker than minThickness is left alone.
    const auto thick = makeFacePairs(Bounds3({0, 0, 0}, {1, 1, 1}), 0.5);
    EXPECT_EQ(thick[4].front, 0);
    EXPECT_EQ(thick[4].back, 1);
}

TEST(FacePair, DegenerateBoxesThrow) {
    EXPECT_THROW(makeFacePairs(Bounds3(), 1e-3), Error);
    EXPECT_THROW(makeFacePairs(Bounds3({0, 0, 1}, {1, 1, 1}), 0), Error);
    EXPECT_THROW(makeFacePairs(Bounds3({0, 0, 0}, {kInfinity, 1, 1}), 1e-3), Error);
    const auto pairs = makeFacePairs(Bounds3({0, 0, 0}, {1, 1, 1}), 1e-3);
    EXPECT_THROW(toCoords(pairs[4], Ray{{0, 0, 0}, {1, 0, 0}}), Error);
}

TEST(FacePair, RoundTripRandomRays) {
    Rng rng(1);
    for (int trial = 0; trial < 20000; ++trial) {
        const auto pairs = makeFacePairs(rng.box(), 1e-4);
        const Ray ray{{rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-100, 100)},
                      rng.unitVector() * std::pow(10.0, rng.uniform(-3, 3))};
        const FacePair& fp = pairs[facePairIndex(ray.dir)];
        ASSERT_NO_FATAL_FAILURE(expectSameLine(fp, ray, toCoords(fp, ray))) << "trial " << trial;
    }
}

TEST(FacePair, RoundTripNear45Degrees) {
    Rng rng(2);
    for (int trial = 0; trial < 20000; ++trial) {
        const auto pairs = makeFacePairs(rng.box(), 1e-4);
        // The dominant component barely wins: by one ulp up to 1e-6 relative.
        const double eps = rng.integer(0, 1) ? std::ldexp(1.0, -52) : rng.uniform(0, 1e-6);
        Vec3 d{1 + eps, 1, rng.integer(0, 1) ? 1 : rng.uniform(0, 1)};
        const int k = rng.integer(0, 2);
        std::swap(d[0], d[k]);
        for (int i = 0; i < 3; ++i)
            if (rng.integer(0, 1))
                d[i] = -d[i];
        const Ray ray{rng.inBox(Bounds3({-20, -20, -20}, {20, 20, 20})), d};
        ASSERT_EQ(facePairIndex(d) / 2, k);
        const FacePair& fp = pairs[facePairIndex(d)];
        ASSERT_NO_FATAL_FAILURE(expectSameLine(fp, ray, toCoords(fp, ray))) << "trial " << trial;
    }
}

TEST(FacePair, RoundTripNearAxialRays) {
    // Rays almost along the pair's axis: nearly parallel to the four side faces of the box.
    Rng rng(3);
    for (int trial = 0; trial < 20000; ++trial) {
        const auto pairs = makeFacePairs(rng.box(), 1e-4);
        const int k = rng.integer(0, 2);
        Vec3 d{0, 0, 0};
        d[k] = rng.integer(0, 1) ? 1 : -1;
        d[(k + 1) % 3] = rng.uniform(-1, 1) * std::pow(10.0, rng.uniform(-300, -3));
        d[(k + 2) % 3] = rng.integer(0, 2) == 0 ? 0.0 : rng.uniform(-1e-9, 1e-9);
        const Ray ray{rng.inBox(Bounds3({-20, -20, -20}, {20, 20, 20})), d};
        const FacePair& fp = pairs[facePairIndex(d)];
        ASSERT_EQ(fp.axis, k);
        ASSERT_NO_FATAL_FAILURE(expectSameLine(fp, ray, toCoords(fp, ray))) << "trial " << trial;
    }
}

TEST(FacePair, RoundTripRaysGrazingTheFacePlanes) {
    // Rays nearly parallel to a pair's face planes, given to that pair anyway: the
    // intercepts are far away, and still exact relative to their size.
    Rng rng(4);
    for (int trial = 0; trial < 20000; ++trial) {
        const auto pairs = makeFacePairs(rng.box(), 1e-4);
        const int k = rng.integer(0, 2);
        Vec3 d = rng.unitVector();
        d[k] = (rng.integer(0, 1) ? 1 : -1) * std::pow(10.0, rng.uniform(-8, -2));
        const FacePair& fp = pairs[2 * k + rng.integer(0, 1)];
        const Ray ray{rng.inBox(Bounds3({-20, -20, -20}, {20, 20, 20})), d};
        ASSERT_NO_FATAL_FAILURE(expectSameLine(fp, ray, toCoords(fp, ray), 1e-12))
            << "trial " << trial;
    }
}

TEST(FacePair, CoordsToRayToCoords) {
    Rng rng(5);
    for (int trial = 0; trial < 20000; ++trial) {
        const auto pairs = makeFacePairs(rng.box(), 1e-4);
        const FacePair& fp = pairs[rng.integer(0, 5)];
        RayCoords x;
        for (int i = 0; i < 4; ++i) x[i] = rng.uniform(fp.lo[i], fp.hi[i]);
        const Ray ray = fromCoords(fp, x);
        const RayCoords y = toCoords(fp, ray);
        double scale = 1;
        for (int i = 0; i < 4; ++i) scale = std::max(scale, std::abs(x[i]));
        for (int i = 0; i < 4; ++i) ASSERT_NEAR(y[i], x[i], 1e-12 * scale) << "trial " << trial;
    }
}

TEST(FacePair, FlatBoxRoundTrip) {
    // A polygon in the plane y = -3, thickened: rays of every pair still round-trip.
    Rng rng(6);
    const auto pairs = makeFacePairs(Bounds3({-2, -3, -1}, {4, -3, 5}), 1e-5);
    EXPECT_GT(pairs[2].back - pairs[2].front, 0);
    for (int trial = 0; trial < 20000; ++trial) {
        const Ray ray{rng.inBox(Bounds3({-10, -10, -10}, {10, 10, 10})), rng.unitVector()};
        const FacePair& fp = pairs[facePairIndex(ray.dir)];
        ASSERT_NO_FATAL_FAILURE(expectSameLine(fp, ray, toCoords(fp, ray))) << "trial " << trial;
    }
}

/// Whether x lies in the root extents of fp.
bool insideRoot(const FacePair& fp, const RayCoords& x) {
    for (int i = 0; i < 4; ++i)
        if (!(x[i] >= fp.lo[i] && x[i] <= fp.hi[i]))
            return false;
    return true;
}

TEST(FacePair, RaysHittingTheBoxCrossBothFacesInside) {
    Rng rng(7);
    for (int trial = 0; trial < 200000; ++trial) {
        const Bounds3 raw = rng.box();
        const double minThickness = 1e-3;
        const auto pairs = makeFacePairs(raw, minThickness);
        // A point of the box (thickened like the pairs), sometimes an exact corner.
        Bounds3 box = raw;
        for (int i = 0; i < 3; ++i)
            if (box.hi[i] - box.lo[i] < minThickness) {
                const double c = 0.5 * (box.lo[i] + box.hi[i]);
                box.lo[i] = c - 0.5 * minThickness;
                box.hi[i] = c + 0.5 * minThickness;
            }
        Vec3 p = rng.integer(0, 3) == 0 ? box.corner(rng.integer(0, 7)) : rng.inBox(box);
        if (rng.integer(0, 3) == 0) {  // on a face
            const int i = rng.integer(0, 2);
            p[i] = rng.integer(0, 1) ? box.lo[i] : box.hi[i];
        }
        // Any direction, sometimes exactly 45° (ties of the dominant component).
        Vec3 d = rng.unitVector();
        if (rng.integer(0, 3) == 0)
            d = {rng.integer(0, 1) ? 1.0 : -1.0, rng.integer(0, 1) ? 1.0 : -1.0,
                 rng.integer(0, 1) ? 1.0 : -rng.uniform(0, 1)};
        // The origin anywhere along the line (the guarantee holds for the whole line), up
        // to 1000 box sizes away.
        const double size = glm::length(box.diagonal());
        const Ray ray{p - d * (rng.uniform(-1, 1) * std::pow(10.0, rng.uniform(-3, 3)) * size), d};
        const FacePair& fp = pairs[facePairIndex(d)];
        const RayCoords x = toCoords(fp, ray);
        ASSERT_TRUE(insideRoot(fp, x)) << "trial " << trial << " pair " << fp.index << " x " << x[0]
                                       << " " << x[1] << " " << x[2] << " " << x[3];
    }
}

TEST(FacePair, RaysMissingTheExpandedFacesAreOutside) {
    // The converse direction is not guaranteed (the faces are larger than the box's
    // shadow), but a ray of the pair that passes far outside the box must be outside.
    const auto pairs = makeFacePairs(Bounds3({0, 0, 0}, {1, 1, 1}), 1e-3);
    const Ray ray{{5, 0.5, -1}, {0, 0, 1}};
    EXPECT_FALSE(insideRoot(pairs[4], toCoords(pairs[4], ray)));
    const Ray inside{{0.5, 0.5, -1}, {0.3, -0.2, 1}};
    EXPECT_TRUE(insideRoot(pairs[4], toCoords(pairs[4], inside)));
}

}  // namespace
}  // namespace irt
