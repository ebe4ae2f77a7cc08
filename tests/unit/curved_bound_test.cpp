// SPDX-License-Identifier: MIT
//
// Tests of the curved and affinely transformed faces (FaceGeometry::Kind::LocalQuadric and
// Ellipse, interp/lia_quadrics.h): on random cylinders, cones and spheres under random affine
// maps (rotations, non-uniform scales, shears), with cells aimed at random points of their
// faces, every cell that proveCoverage accepts must have every sampled ray's first hit (the
// real Shape::intersect) on the claimed face, and its bound (boundLocalRadiance, and the hit
// point and normal of intersectFace) must contain the exact radiance, point and normal
// (Shape::finishHit) of those rays. Both outcomes must occur, and cells across a rim or a
// silhouette must be refused. The leaving root (rays inside the solid) is checked likewise.
#include <gtest/gtest.h>

#include "property_util.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "geometry/shape.h"
#include "interp/coverage.h"
#include "interp/lia_geometry.h"
#include "interp/radiance_bound.h"
#include "render/shading.h"

namespace irt {
namespace {

using Random = testing::Draw;

enum class Solid { Cylinder, Cone, PointedCone, Sphere };
constexpr Solid kSolids[] = {Solid::Cylinder, Solid::Cone, Solid::PointedCone, Solid::Sphere};

/// A random affine map: rotation and non-uniform scale, composed twice (a shear in general).
Transform randomTransform(Random& rnd) {
    auto one = [&] {
        TransformDesc t;
        t.rotateDeg = {rnd.uniform(-180, 180), rnd.uniform(-180, 180), rnd.uniform(-180, 180)};
        t.scale = {rnd.uniform(0.4, 2.0), rnd.uniform(0.4, 2.0), rnd.uniform(0.4, 2.0)};
        t.translate = {rnd.uniform(-2, 2), rnd.uniform(-2, 2), rnd.uniform(-2, 2)};
        return Transform::fromDesc(t);
    };
    return one() * one();
}

Shape randomShape(Random& rnd, Solid solid) {
    const Transform t = randomTransform(rnd);
    switch (solid) {
        case Solid::Cylinder:
            return Shape::make(CylinderDesc{{0, 0, 0}, {0, 0, rnd.uniform(0.5, 2)}, 0.7}, t);
        case Solid::Cone:
            return Shape::make(
                ConeDesc{{0, 0, 0}, {0, rnd.uniform(0.5, 2), 0}, 1.0, rnd.uniform(0.1, 1.5)}, t);
        case Solid::PointedCone:
            return Shape::make(ConeDesc{{0, 0, 0}, {rnd.uniform(0.5, 2), 0, 0}, 0.8, 0.0}, t);
        case Solid::Sphere:
            return Shape::make(SphereDesc{{0, 0, 0}, rnd.uniform(0.3, 1.5)}, t);
    }
    throw Error("unreachable");
}

RayCoords absolute(const CellRays& cell, const RayCoords& x) {
    return {cell.centre[0] + x[0], cell.centre[1] + x[1], cell.centre[2] + x[2],
            cell.centre[3] + x[3]};
}

RayCoords randomPoint(Random& rnd, const CellRays& cell) {
    RayCoords x;
    for (int j = 0; j < 4; ++j) x[j] = cell.delta[j] * rnd.uniform(-1, 1);
    return absolute(cell, x);
}

struct CurvedCase {
    Shape shape;
    FacePair fp;
    CellRays cell;
    int face = -1;  ///< the face the centre ray hits
};

/// A cell of a random face pair of the shape, centred on a line that hits it, of
/// half-width size·10^[logLo, logHi].
CurvedCase makeCase(Random& rnd, Solid solid, double logLo, double logHi) {
    for (;;) {
        CurvedCase c{randomShape(rnd, solid), {}, {}, -1};
        const Bounds3 b = c.shape.worldBounds();
        const auto pairs = makeFacePairs(b, 1e-3);
        c.fp = pairs[static_cast<int>(rnd.uniform(0, 6))];
        // A line through a random point of the box, dominant along the pair's axis.
        Vec3 dir(rnd.uniform(-0.9, 0.9), rnd.uniform(-0.9, 0.9), rnd.uniform(-0.9, 0.9));
        dir[c.fp.axis] = c.fp.sign;
        Vec3 target;
        for (int k = 0; k < 3; ++k) target[k] = rnd.uniform(b.lo[k], b.hi[k]);
        const double t0 = (c.fp.front - target[c.fp.axis]) / dir[c.fp.axis];
        const double t1 = (c.fp.back - target[c.fp.axis]) / dir[c.fp.axis];
        const RayCoords centre{target[c.fp.u] + t0 * dir[c.fp.u], target[c.fp.v] + t0 * dir[c.fp.v],
                               target[c.fp.u] + t1 * dir[c.fp.u],
                               target[c.fp.v] + t1 * dir[c.fp.v]};
        SurfaceHit hit;
        if (!c.shape.intersect(fromCoords(c.fp, centre), 0.0, kInfinity, &hit))
            continue;
        c.face = hit.face;
        c.cell.fp = c.fp;
        c.cell.centre = centre;
        const double size = glm::length(b.diagonal());
        const double scale = size * std::pow(10.0, rnd.uniform(logLo, logHi));
        for (double& d : c.cell.delta) d = scale * rnd.uniform(0.2, 1.0);
        return c;
    }
}

/// The face of the line's first hit on the shape (−1 on a miss).
int firstFace(const Shape& shape, const Ray& line) {
    SurfaceHit hit;
    return shape.intersect(line, 0.0, kInfinity, &hit) ? hit.face : -1;
}

/// The base tracer's local radiance at the first hit of `line` (shadeLocal, all lights lit),
/// with the shape's own point and normal; also returns them.
Color exactRadiance(const Shape& shape, const LocalShading& sh, const Ray& line, Vec3* p, Vec3* n) {
    SurfaceHit hit;
    if (!shape.intersect(line, 0.0, kInfinity, &hit))
        return Color(std::numeric_limits<double>::quiet_NaN());
    shape.finishHit(line, &hit);
    const Vec3 I = glm::normalize(line.dir);
    const Vec3 N = glm::dot(hit.n, I) < 0.0 ? hit.n : -hit.n;
    *p = hit.p;
    *n = N;
    return testing::referenceLocalShading(hit.p, N, I, sh);
}

LocalShading randomShading(Random& rnd, const Bounds3& b) {
    LocalShading sh;
    sh.diffuse = rnd.color(0, 1);
    sh.specular = rnd.uniform(0, 1) < 0.7 ? rnd.color(0, 1) : Color(0.0);
    sh.roughness = rnd.uniform(0.1, 0.5);
    sh.ambient = rnd.color(0, 0.1);
    const int lights = 1 + static_cast<int>(rnd.uniform(0, 2));
    for (int i = 0; i < lights; ++i) {
        Light l;
        l.color = rnd.color(0.2, 1.0);
        if (rnd.uniform(0, 1) < 0.7) {
            l.type = LightDesc::Type::Point;
            l.position =
                b.center() + rnd.uniform(2.0, 4.0) * glm::length(b.diagonal()) * rnd.unitVector();
            l.inverseSquare = rnd.uniform(0, 1) < 0.5;
        } else {
            l.type = LightDesc::Type::Directional;
            l.toLight = rnd.unitVector();
        }
        sh.litLights.push_back(l);
    }
    return sh;
}

/// Within [lo − slack, hi + slack] for the double evaluation of the reference.
bool near(const Interval& r, double v, double scale) {
    const double s = 1e-9 * (1.0 + scale);
    return v >= r.lower() - s && v <= r.upper() + s;
}

/// The quadrilinear interpolation at absolute coordinates x of the 16 corner samples.
Color quadrilinear(const std::array<Color, 16>& corners, const CellRays& cell, const RayCoords& x) {
    Color r(0.0);
    for (int i = 0; i < 16; ++i) {
        double w = 1.0;
        for (int j = 0; j < 4; ++j) {
            const double s = cell.delta[j] > 0.0 ? (x[j] - cell.centre[j]) / cell.delta[j] : 0.0;
            w *= (i >> j) & 1 ? 0.5 * (1.0 + s) : 0.5 * (1.0 - s);
        }
        r += w * corners[i];
    }
    return r;
}

TEST(CurvedFaces, FaceGeometryDescribesCurvedSidesAndTransformedSolids) {
    Random rnd(5);
    for (Solid solid : kSolids) {
        const Shape s = randomShape(rnd, solid);
        const auto side = s.faceGeometry(0);
        ASSERT_TRUE(side.has_value());
        EXPECT_EQ(side->kind, FaceGeometry::Kind::LocalQuadric);
        EXPECT_FALSE(side->isPlanar());
        EXPECT_EQ(side->quadric, solid == Solid::Sphere     ? FaceGeometry::Quadric::Sphere
                                 : solid == Solid::Cylinder ? FaceGeometry::Quadric::Cylinder
                                                            : FaceGeometry::Quadric::Cone);
        for (int f = 1; f < s.faceCount(); ++f) {
            const auto cap = s.faceGeometry(f);
            ASSERT_TRUE(cap.has_value());
            EXPECT_EQ(cap->kind, FaceGeometry::Kind::Ellipse);  // sheared: not round
            EXPECT_TRUE(cap->isPlanar());
        }
    }
    // A round sphere keeps the world-space fast path; a round cylinder's caps are disks.
    EXPECT_EQ(Shape::make(SphereDesc{{1, 2, 3}, 0.5}, Transform()).faceGeometry(0)->kind,
              FaceGeometry::Kind::Sphere);
    EXPECT_EQ(
        Shape::make(CylinderDesc{{0, 0, 0}, {1, 2, 0.5}, 0.7}, Transform()).faceGeometry(1)->kind,
        FaceGeometry::Kind::Disk);
}

TEST(CurvedFaces, AcceptedCellsHitTheFaceFirstEverywhere) {
    Random rnd(41);
    for (Solid solid : kSolids) {
        std::map<int, int> acceptedByFace;
        int accepted = 0, refusedWithAMiss = 0, total = 0;
        for (int n = 0; n < 1500; ++n) {
            const CurvedCase c = makeCase(rnd, solid, -3.5, -0.5);
            const auto face = c.shape.faceGeometry(c.face);
            ASSERT_TRUE(face.has_value());
            ++total;
            const bool ok = proveCoverage(c.cell, *face);
            bool anyMiss = false;
            for (int i = 0; i < 16 && !anyMiss; ++i)
                anyMiss = firstFace(c.shape, fromCoords(c.fp, cellCorner(c.cell, i))) != c.face;
            for (int s = 0; s < 300 && !anyMiss; ++s)
                anyMiss = firstFace(c.shape, fromCoords(c.fp, randomPoint(rnd, c.cell))) != c.face;
            ASSERT_FALSE(ok && anyMiss) << "accepted a cell with a ray off the face, solid "
                                        << static_cast<int>(solid) << " case " << n;
            accepted += ok;
            acceptedByFace[c.face] += ok;
            refusedWithAMiss += anyMiss;
        }
        // Both outcomes occur, on the side and on the caps, so the check tested something.
        EXPECT_GT(accepted, total / 5) << static_cast<int>(solid);
        EXPECT_GT(refusedWithAMiss, total / 20) << static_cast<int>(solid);
        EXPECT_GT(acceptedByFace[0], total / 10) << static_cast<int>(solid);
        if (solid != Solid::Sphere) {
            EXPECT_GT(acceptedByFace[1], 0) << static_cast<int>(solid);
        }
    }
}

TEST(CurvedFaces, BoundContainsExactRadiancePointAndNormal) {
    Random rnd(42);
    using lia::LinearArith;
    for (Solid solid : kSolids) {
        int checked = 0, bounded = 0, onFace = 0;
        double maxRatio = 0.0;
        for (int n = 0; n < 1200; ++n) {
            const CurvedCase c = makeCase(rnd, solid, -4.0, -1.5);
            const auto face = c.shape.faceGeometry(c.face);
            if (!proveCoverage(c.cell, *face))
                continue;
            ++checked;
            const Bounds3 b = c.shape.worldBounds();
            const double size = glm::length(b.diagonal());
            const LocalShading sh = randomShading(rnd, b);
            const CellBound bound = boundLocalRadiance(c.cell, *face, sh);

            // The hit point and the facing normal of intersectFace.
            const LinearArith ar{LinearDomain(c.cell.delta)};
            const auto lines = lia::cellLines(ar, c.fp, c.cell.centre);
            const char* why = nullptr;
            const auto hit = lia::intersectFace(ar, lines, *face, false, &why);
            ASSERT_TRUE(hit.has_value()) << why;
            EXPECT_TRUE(hit->frontSide);
            // Through world space and back the local z is looser than coverage's own, so
            // this may refuse; it must hold for most covered cells.
            onFace += lia::provePointOnFace(ar, hit->p, *face);

            std::array<Color, 16> corners;
            for (int i = 0; i < 16; ++i) {
                Vec3 p, nn;
                corners[i] =
                    exactRadiance(c.shape, sh, fromCoords(c.fp, cellCorner(c.cell, i)), &p, &nn);
            }
            bounded += bound.bounded;
            for (int s = 0; s < 100; ++s) {
                const RayCoords x = randomPoint(rnd, c.cell);
                Vec3 p, nn;
                const Color exact = exactRadiance(c.shape, sh, fromCoords(c.fp, x), &p, &nn);
                std::array<double, 4> xc;
                for (int j = 0; j < 4; ++j) xc[j] = x[j] - c.cell.centre[j];
                for (int k = 0; k < 3; ++k) {
                    ASSERT_TRUE(near(hit->p[k].range(), p[k], size)) << "point, case " << n;
                    ASSERT_TRUE(near(hit->n[k].range(), nn[k], 1.0)) << "normal, case " << n;
                    // The linear form itself, evaluated at x, must enclose the exact value.
                    ASSERT_TRUE(near(hit->p[k].evaluate(xc), p[k], size))
                        << "point at x, case " << n;
                }
                if (!bound.bounded)
                    continue;
                const Color interp = quadrilinear(corners, c.cell, x);
                for (int ch = 0; ch < 3; ++ch) {
                    ASSERT_TRUE(near(bound.range[ch], exact[ch], exact[ch]))
                        << "radiance, case " << n;
                    const double err = std::abs(interp[ch] - exact[ch]);
                    ASSERT_LE(err, bound.error[ch] + 1e-12 * (1 + exact[ch])) << "case " << n;
                    if (bound.error[ch] > 0.0)
                        maxRatio = std::max(maxRatio, err / bound.error[ch]);
                }
            }
        }
        EXPECT_GT(checked, 200) << static_cast<int>(solid);
        EXPECT_GT(bounded, checked / 4) << static_cast<int>(solid);
        EXPECT_GT(onFace, checked * 9 / 10) << static_cast<int>(solid);
        std::cout << "solid " << static_cast<int>(solid) << ": " << checked << " covered, "
                  << bounded << " bounded, max |f~ - f| / e = " << maxRatio << "\n";
    }
}

TEST(CurvedFaces, RefusesCellsAcrossTheRimOrTheSilhouette) {
    // An upright unit cylinder (radius 1, z ∈ [0, 1]) seen along −y: rays aimed at the rim
    // z = 1 hit the side below it and the top cap (from above: no, the cap faces +z, so
    // they pass over) or miss; rays at the silhouette x = ±1 graze.
    const Shape cyl = Shape::make(CylinderDesc{{0, 0, 0}, {0, 0, 1}, 1.0}, Transform());
    const auto side = cyl.faceGeometry(0);
    ASSERT_TRUE(side.has_value());
    const auto pairs = makeFacePairs(cyl.worldBounds(), 1e-3);
    const FacePair fp = pairs[3];  // −y: front y = 1, back y = −1
    ASSERT_EQ(fp.axis, 1);
    ASSERT_EQ(fp.sign, -1);
    // Coordinates: u = z, v = x. A straight line along −y through (x, z): (z, x, z, x).
    auto cell = [&](double x, double z, double h) {
        return CellRays{fp, {z, x, z, x}, {h, h, h, h}};
    };
    EXPECT_TRUE(proveCoverage(cell(0.2, 0.5, 0.01), *side));
    EXPECT_TRUE(proveCoverage(cell(0.97, 0.5, 0.01), *side));
    EXPECT_FALSE(proveCoverage(cell(0.2, 1.0, 0.01), *side));    // across the top rim
    EXPECT_FALSE(proveCoverage(cell(0.2, 0.0, 0.01), *side));    // across the bottom rim
    EXPECT_FALSE(proveCoverage(cell(1.0, 0.5, 0.01), *side));    // across the silhouette
    EXPECT_FALSE(proveCoverage(cell(0.995, 0.5, 0.01), *side));  // some corners miss
    EXPECT_EQ(firstFace(cyl, fromCoords(fp, {0.5, 1.004, 0.5, 1.004})), -1);
    // Just inside the rim: accepted, and every ray hits the side (not the cap).
    const CellRays belowRim = cell(0.2, 0.99, 0.002);
    EXPECT_TRUE(proveCoverage(belowRim, *side));
    for (int i = 0; i < 16; ++i)
        EXPECT_EQ(firstFace(cyl, fromCoords(fp, cellCorner(belowRim, i))), 0);

    // Seen from above the top cap (along −z), a tilted cell whose rays enter through the
    // cap for some and the side for others.
    const FacePair down = pairs[5];
    ASSERT_EQ(down.axis, 2);
    // Lines from (1, 0, 1) on the top plane to (0, 0, 0): through the rim, so the cell's
    // rays enter through the cap for some and the side for others.
    const CellRays tilted{down, {1.0, 0.0, 0.0, 0.0}, {0.05, 0.05, 0.05, 0.05}};
    EXPECT_EQ(firstFace(cyl, fromCoords(down, {1.03, 0.0, 0.0, 0.0})), 0);
    EXPECT_FALSE(proveCoverage(tilted, *side));
    const auto top = cyl.faceGeometry(2);
    EXPECT_FALSE(proveCoverage(tilted, *top));
    // Rays along −z never meet the side: D = 0 everywhere (A = 0).
    EXPECT_FALSE(
        proveCoverage(CellRays{down, {0.3, 0.3, 0.3, 0.3}, {0.01, 0.01, 0.01, 0.01}}, *side));
    EXPECT_TRUE(
        proveCoverage(CellRays{down, {0.3, 0.3, 0.3, 0.3}, {0.01, 0.01, 0.01, 0.01}}, *top));
}

TEST(CurvedFaces, RefusesEllipsoidCellsWhoseCornersHitButInteriorMisses) {
    // As Coverage.RefusesSphereCellsWhoseCornersHitButInteriorMisses, on an ellipsoid: search
    // wide cells whose 16 corner lines meet it while an interior line misses.
    TransformDesc t;
    t.rotateDeg = {25, -40, 10};
    t.scale = {1.2, 0.9, 1.0};
    const Shape s = Shape::make(SphereDesc{{0, 0, 0}, 1.0}, Transform::fromDesc(t));
    const auto face = s.faceGeometry(0);
    ASSERT_EQ(face->kind, FaceGeometry::Kind::LocalQuadric);
    // A thin face pair through the middle (as in the sphere test): steep, wide bundles.
    CellRays cell;
    cell.fp.axis = 2;
    cell.fp.sign = 1;
    cell.fp.index = 4;
    cell.fp.u = 0;
    cell.fp.v = 1;
    cell.fp.front = -0.3;
    cell.fp.back = 0.3;
    Random rnd(6);
    auto meets = [&](const RayCoords& x) {
        SolidSpan span;
        return s.span(fromCoords(cell.fp, x), &span) && span.t1 > span.t0;
    };
    int found = 0;
    for (int trial = 0; trial < 1000000 && found < 3; ++trial) {
        for (int j = 0; j < 4; ++j) {
            cell.centre[j] = rnd.uniform(-3, 3);
            cell.delta[j] = rnd.uniform(0.05, 1.45);
        }
        bool cornersHit = true;
        for (int i = 0; i < 16 && cornersHit; ++i) cornersHit = meets(cellCorner(cell, i));
        if (!cornersHit)
            continue;
        bool interiorMiss = false;
        for (int k = 0; k < 3000 && !interiorMiss; ++k)
            interiorMiss = !meets(randomPoint(rnd, cell));
        if (!interiorMiss)
            continue;
        ++found;
        EXPECT_FALSE(proveCoverage(cell, *face));
    }
    EXPECT_EQ(found, 3);
}

TEST(CurvedFaces, LeavingRootIsWhereRaysInsideTheSolidLeave) {
    // Bundles starting inside the solid (a small box of origins around an interior point,
    // directions around a fixed one): the leaving root of intersectFace holds the exact exit
    // point, and every sampled exit is on the face where provePointOnFace says so.
    Random rnd(44);
    int proven = 0;
    for (Solid solid : kSolids) {
        for (int n = 0; n < 300; ++n) {
            const Shape s = randomShape(rnd, solid);
            const auto side = s.faceGeometry(0);
            // An interior point: the midpoint of a chord through the solid's centre.
            const Bounds3 b = s.worldBounds();
            const Vec3 from = b.center() + 3.0 * glm::length(b.diagonal()) * rnd.unitVector();
            const Ray chord{from, b.center() - from};
            SolidSpan cs;
            if (!s.span(chord, &cs))
                continue;
            const Vec3 origin = chord.at(0.5 * (cs.t0 + cs.t1));
            const Vec3 dir = rnd.unitVector();
            const double h = 1e-3 * glm::length(b.diagonal());
            // Four variables: two for the origin (along e1, e2), two for the direction.
            const Vec3 e1 = glm::normalize(glm::cross(dir, rnd.unitVector()));
            const Vec3 e2 = glm::cross(dir, e1);
            const lia::LinearArith ar{LinearDomain({h, h, h, h})};
            lia::Bundle<lia::LinearArith> bundle{lia::constantVec(ar, Vec3(0.0)),
                                                 lia::constantVec(ar, Vec3(0.0))};
            for (int k = 0; k < 3; ++k) {
                bundle.origin[k] = LinearInterval::variable(ar.domain, 0) * e1[k] +
                                   LinearInterval::variable(ar.domain, 1) * e2[k] + origin[k];
                bundle.dir[k] = LinearInterval::variable(ar.domain, 2) * e1[k] +
                                LinearInterval::variable(ar.domain, 3) * e2[k] + dir[k];
            }
            const char* why = nullptr;
            const auto hit = lia::intersectFace(ar, bundle, *side, true, &why);
            if (!hit)
                continue;
            EXPECT_FALSE(hit->frontSide);
            const bool onFace = lia::provePointOnFace(ar, hit->p, *side);
            proven += onFace;
            for (int k = 0; k < 50; ++k) {
                const std::array<double, 4> x{rnd.uniform(-h, h), rnd.uniform(-h, h),
                                              rnd.uniform(-h, h), rnd.uniform(-h, h)};
                const Ray ray{origin + x[0] * e1 + x[1] * e2, dir + x[2] * e1 + x[3] * e2};
                SolidSpan inside;
                if (!s.span(ray, &inside) || !(inside.t0 < 0.0 && inside.t1 > 0.0))
                    continue;  // this origin is not inside the solid
                SurfaceHit sh;
                ASSERT_TRUE(s.intersect(ray, 0.0, kInfinity, &sh));
                if (onFace) {
                    ASSERT_EQ(sh.face, 0) << "case " << n;
                }
                if (sh.face != 0)
                    continue;
                s.finishHit(ray, &sh);
                const double size = glm::length(b.diagonal());
                for (int c = 0; c < 3; ++c) {
                    ASSERT_TRUE(near(hit->p[c].range(), sh.p[c], size)) << "case " << n;
                    ASSERT_TRUE(near(hit->n[c].range(), -sh.n[c], 1.0)) << "case " << n;
                }
            }
        }
    }
    EXPECT_GT(proven, 300);
}

}  // namespace
}  // namespace irt
