// SPDX-License-Identifier: MIT
//
// Tests of the face-coverage proof (interp/coverage.h): cells it accepts must have every
// ray hit the face (checked by sampling), cells whose 16 corner rays hit the face while an
// interior ray misses must be refused (found by search near a sphere's rim, and built for a
// plane seen edge-on), and cells well inside a face must be accepted.
#include "interp/coverage.h"

#include <gtest/gtest.h>

#include "property_util.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace irt {
namespace {

/// Whether the line's first meeting with the face's object is on the face, entering when
/// the face is a solid's (computed plainly in double, as the renderer would).
bool hitsFace(const FaceGeometry& face, const Ray& line) {
    if (face.kind == FaceGeometry::Kind::Sphere) {
        const Vec3 w = line.origin - face.center;
        const double a = glm::dot(line.dir, line.dir), b = glm::dot(w, line.dir);
        const double c = glm::dot(w, w) - face.radius * face.radius;
        const double d = b * b - a * c;
        return d > 0.0 && (-b - std::sqrt(d)) / a >= -1e-12;
    }
    const double nd = glm::dot(face.normal, line.dir);
    if (nd == 0.0 || (face.solidFace && nd > 0.0))
        return false;
    const Vec3 p0 = face.kind == FaceGeometry::Kind::ConvexPolygon ? face.vertices[0] : face.center;
    const Vec3 p = line.at(glm::dot(face.normal, p0 - line.origin) / nd);
    if (face.kind == FaceGeometry::Kind::Disk)
        return glm::length(p - face.center) <= face.radius;
    int sign = 0;
    for (std::size_t j = 0; j < face.vertices.size(); ++j) {
        const Vec3& a = face.vertices[j];
        const Vec3& b = face.vertices[(j + 1) % face.vertices.size()];
        const double g = glm::dot(face.normal, glm::cross(b - a, p - a));
        const int s = g > 0.0 ? 1 : g < 0.0 ? -1 : 0;
        if (s == 0 || (sign != 0 && s != sign))
            return false;
        sign = s;
    }
    return true;
}

FacePair facePair(int axis, int sign, double front, double back) {
    FacePair fp;
    fp.axis = axis;
    fp.sign = sign;
    fp.index = 2 * axis + (sign < 0);
    fp.u = (axis + 1) % 3;
    fp.v = (axis + 2) % 3;
    fp.front = front;
    fp.back = back;
    return fp;
}

RayCoords absolute(const CellRays& cell, const RayCoords& x) {
    return {cell.centre[0] + x[0], cell.centre[1] + x[1], cell.centre[2] + x[2],
            cell.centre[3] + x[3]};
}

using Random = testing::Draw;

/// A random face (kind given) with its bounds, and a cell aimed at a point of it at
/// fraction `reach` of its radius from the centre (spheres: anywhere on the side facing
/// the rays), of half-width size·10^[logLo, logHi].
struct CoverageCase {
    FaceGeometry face;
    CellRays cell;
    Vec3 dir;
};

CoverageCase makeCase(Random& rnd, FaceGeometry::Kind kind, double reach, double logLo,
                      double logHi, double minCosine) {
    CoverageCase c;
    FaceGeometry& f = c.face;
    f.kind = kind;
    const Vec3 centre(rnd.uniform(-2, 2), rnd.uniform(-2, 2), rnd.uniform(-2, 2));
    f.center = centre;
    f.radius = rnd.uniform(0.3, 2.0);
    Bounds3 bounds(centre - Vec3(f.radius), centre + Vec3(f.radius));
    Vec3 e1(0.0), e2(0.0);
    if (kind != FaceGeometry::Kind::Sphere) {
        f.normal = rnd.unitVector();
        f.solidFace = rnd.uniform(0, 1) < 0.5;
        e1 = glm::normalize(
            glm::cross(f.normal, std::abs(f.normal.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
        e2 = glm::cross(f.normal, e1);
        if (kind == FaceGeometry::Kind::ConvexPolygon) {
            // A jittered regular polygon (no slivers), counter-clockwise about the normal.
            const int count = 3 + static_cast<int>(rnd.uniform(0, 6));
            for (int i = 0; i < count; ++i) {
                const double a = (i + 0.3 * rnd.uniform(0, 1)) * 2 * std::numbers::pi / count;
                f.vertices.push_back(centre + f.radius * (std::cos(a) * e1 + std::sin(a) * e2));
            }
        }
    }
    const double size = 2.0 * f.radius;
    for (;;) {
        const int axis = static_cast<int>(rnd.uniform(0, 3));
        const int sign = rnd.uniform(0, 1) < 0.5 ? 1 : -1;
        c.cell.fp = facePair(axis, sign, sign > 0 ? bounds.lo[axis] : bounds.hi[axis],
                             sign > 0 ? bounds.hi[axis] : bounds.lo[axis]);
        c.dir = Vec3(rnd.uniform(-0.8, 0.8), rnd.uniform(-0.8, 0.8), rnd.uniform(-0.8, 0.8));
        c.dir[axis] = sign;
        Vec3 target;
        if (kind == FaceGeometry::Kind::Sphere) {
            Vec3 m = rnd.unitVector();
            if (glm::dot(m, c.dir) > 0.0)
                m = -m;
            if (-glm::dot(m, glm::normalize(c.dir)) < minCosine)
                continue;
            target = centre + f.radius * m;
        } else {
            if (std::abs(glm::dot(f.normal, glm::normalize(c.dir))) < minCosine)
                continue;
            if (f.solidFace && glm::dot(f.normal, c.dir) > 0.0)
                f.normal = -f.normal;  // aim at the outside of a solid's face
            const double rr = reach * f.radius * std::sqrt(rnd.uniform(0, 1));
            const double a = rnd.uniform(0, 2 * std::numbers::pi);
            target = centre + rr * (std::cos(a) * e1 + std::sin(a) * e2);
        }
        const FacePair& fp = c.cell.fp;
        const double t0 = (fp.front - target[axis]) / c.dir[axis];
        const double t1 = (fp.back - target[axis]) / c.dir[axis];
        c.cell.centre = {target[fp.u] + t0 * c.dir[fp.u], target[fp.v] + t0 * c.dir[fp.v],
                         target[fp.u] + t1 * c.dir[fp.u], target[fp.v] + t1 * c.dir[fp.v]};
        const double scale = size * std::pow(10.0, rnd.uniform(logLo, logHi));
        for (double& d : c.cell.delta) d = scale * rnd.uniform(0.2, 1.0);
        return c;
    }
}

constexpr std::array<FaceGeometry::Kind, 3> kKinds{
    FaceGeometry::Kind::ConvexPolygon, FaceGeometry::Kind::Disk, FaceGeometry::Kind::Sphere};

TEST(Coverage, AcceptedCellsHitTheFaceEverywhere) {
    Random rnd(77);
    for (FaceGeometry::Kind kind : kKinds) {
        int accepted = 0, refusedWithAMiss = 0, total = 0;
        for (int n = 0; n < 700; ++n) {
            // Aimed anywhere near the face, sizes up to the face's: many straddle an edge.
            const CoverageCase c = makeCase(rnd, kind, 1.2, -3.0, -0.3, 0.0);
            ++total;
            const bool ok = proveCoverage(c.cell, c.face);
            bool anyMiss = false;
            for (int i = 0; i < 16 && !anyMiss; ++i)
                anyMiss = !hitsFace(c.face, fromCoords(c.cell.fp, cellCorner(c.cell, i)));
            for (int s = 0; s < 300 && !anyMiss; ++s)
                anyMiss = !hitsFace(
                    c.face, fromCoords(c.cell.fp, absolute(c.cell, rnd.point(c.cell.delta))));
            ASSERT_FALSE(ok && anyMiss) << "accepted a cell with a missing ray, kind "
                                        << static_cast<int>(kind) << " case " << n;
            accepted += ok;
            refusedWithAMiss += anyMiss;
        }
        // Both outcomes occur, so the check above tested something.
        EXPECT_GT(accepted, total / 5);
        EXPECT_GT(refusedWithAMiss, total / 10);
    }
}

TEST(Coverage, CellsWellInsideAFaceAreAccepted) {
    Random rnd(78);
    for (FaceGeometry::Kind kind : kKinds) {
        int accepted = 0;
        constexpr int kCells = 400;
        for (int n = 0; n < kCells; ++n) {
            // Within 0.15 R of the centre: inside even the thinnest jittered triangle.
            const CoverageCase c = makeCase(rnd, kind, 0.15, -4.0, -2.0, 0.3);
            accepted += proveCoverage(c.cell, c.face);
        }
        EXPECT_GE(accepted, kCells * 98 / 100) << static_cast<int>(kind);
    }
}

// With the sphere sticking out of a thin slab between the faces, D is not concave in each
// coordinate and its minimum can be inside the cell: corners all hit, an interior ray
// misses. (With the sphere inside the slab, as face pairs built from its bounds always
// have, that cannot happen; coverage.cpp relies on the discriminant's interval range
// either way.)
TEST(Coverage, RefusesSphereCellsWhoseCornersHitButInteriorMisses) {
    FaceGeometry sphere;
    sphere.kind = FaceGeometry::Kind::Sphere;
    sphere.radius = 1.0;
    CellRays cell;
    cell.fp = facePair(2, 1, -0.3, 0.3);
    Random rnd(5);
    int found = 0;
    for (int trial = 0; trial < 3000000 && found < 3; ++trial) {
        for (int j = 0; j < 4; ++j) {
            cell.centre[j] = rnd.uniform(-3, 3);
            cell.delta[j] = rnd.uniform(0.05, 1.45);
        }
        bool cornersHit = true;
        for (int i = 0; i < 16 && cornersHit; ++i) {
            const Ray l = fromCoords(cell.fp, cellCorner(cell, i));
            const Vec3 w = l.origin - sphere.center;
            const double b = glm::dot(w, l.dir);
            cornersHit = b * b - glm::dot(l.dir, l.dir) * (glm::dot(w, w) - 1.0) > 0.0;
        }
        if (!cornersHit)
            continue;
        bool interiorMiss = false;
        for (int s = 0; s < 3000 && !interiorMiss; ++s) {
            const Ray l = fromCoords(cell.fp, absolute(cell, rnd.point(cell.delta)));
            const Vec3 w = l.origin - sphere.center;
            const double b = glm::dot(w, l.dir);
            interiorMiss = b * b - glm::dot(l.dir, l.dir) * (glm::dot(w, w) - 1.0) < 0.0;
        }
        if (!interiorMiss)
            continue;
        ++found;
        EXPECT_FALSE(proveCoverage(cell, sphere));
    }
    EXPECT_EQ(found, 3);
}

TEST(Coverage, RefusesAPlaneSeenEdgeOnBetweenItsCorners) {
    // The square z = 0, |x|, |y| ≤ 100, and lines from x = −1 to x = 1 (u = y, v = z): every
    // corner line crosses z = 0 inside the square, but where b = d (z the same at both ends)
    // the line runs parallel to the plane and misses it.
    FaceGeometry square;
    square.kind = FaceGeometry::Kind::ConvexPolygon;
    square.normal = Vec3(0, 0, 1);
    square.vertices = {Vec3(-100, -100, 0), Vec3(100, -100, 0), Vec3(100, 100, 0),
                       Vec3(-100, 100, 0)};
    CellRays cell;
    cell.fp = facePair(0, 1, -1.0, 1.0);
    cell.centre = {0.0, 0.015, 0.0, 0.0175};
    cell.delta = {0.1, 0.005, 0.1, 0.0125};
    for (int i = 0; i < 16; ++i)
        ASSERT_TRUE(hitsFace(square, fromCoords(cell.fp, cellCorner(cell, i)))) << i;
    ASSERT_FALSE(hitsFace(square, fromCoords(cell.fp, {0.0, 0.015, 0.0, 0.015})));
    EXPECT_FALSE(proveCoverage(cell, square));

    // The same square, with both ends on one side: n·I keeps its sign, all hits inside.
    cell.centre = {0.0, 0.5, 0.0, -0.5};
    EXPECT_TRUE(proveCoverage(cell, square));
    // A solid's face is covered only entering: here n·I < 0 (z falls from 0.5 to −0.5).
    square.solidFace = true;
    EXPECT_TRUE(proveCoverage(cell, square));
    square.normal = Vec3(0, 0, -1);  // the face of a solid above z = 0, left from inside
    EXPECT_FALSE(proveCoverage(cell, square));
    square.solidFace = false;  // a lone polygon is hit from either side
    EXPECT_TRUE(proveCoverage(cell, square));
}

TEST(Coverage, RefusesCellsAcrossAnEdgeOrRim) {
    FaceGeometry square;
    square.kind = FaceGeometry::Kind::ConvexPolygon;
    square.normal = Vec3(0, 0, 1);
    square.vertices = {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)};
    CellRays cell;
    cell.fp = facePair(2, -1, 1.0, -1.0);  // straight down through z = 0 at t = 0.5
    cell.delta = {0.01, 0.01, 0.01, 0.01};
    cell.centre = {0.5, 0.5, 0.5, 0.5};
    EXPECT_TRUE(proveCoverage(cell, square));
    cell.centre = {1.0, 0.5, 1.0, 0.5};  // astride the edge x = 1
    EXPECT_FALSE(proveCoverage(cell, square));
    cell.centre = {0.985, 0.5, 0.985, 0.5};  // every hit inside, by 0.005
    EXPECT_TRUE(proveCoverage(cell, square));
    cell.centre = {0.995, 0.5, 0.995, 0.5};
    cell.delta = {0.005 - 2e-6, 0.01, 0.005 - 2e-6, 0.01};  // hits up to x = 1 − 2e-6
    EXPECT_TRUE(proveCoverage(cell, square));
    cell.delta = {0.005 + 2e-12, 0.01, 0.005 + 2e-12, 0.01};  // a corner hit at 1 + 2e-12
    EXPECT_FALSE(proveCoverage(cell, square));

    FaceGeometry disk;
    disk.kind = FaceGeometry::Kind::Disk;
    disk.normal = Vec3(0, 0, 1);
    disk.radius = 1.0;
    cell.delta = {0.01, 0.01, 0.01, 0.01};
    cell.centre = {0.0, 0.5, 0.0, 0.5};
    EXPECT_TRUE(proveCoverage(cell, disk));
    cell.centre = {0.7, 0.7, 0.7, 0.7};  // the corners of the square (0.71..) leave the disk
    EXPECT_FALSE(proveCoverage(cell, disk));
    cell.centre = {0.69, 0.69, 0.69, 0.69};  // hits within |p| ≤ 0.7·√2 = 0.9899
    EXPECT_TRUE(proveCoverage(cell, disk));
}

TEST(Coverage, RefusesMalformedInput) {
    FaceGeometry disk;
    disk.kind = FaceGeometry::Kind::Disk;
    disk.normal = Vec3(0, 0, 1);
    disk.radius = 1.0;
    CellRays cell;
    cell.fp = facePair(2, -1, 1.0, -1.0);
    cell.delta = {0.01, 0.01, 0.01, 0.01};
    ASSERT_TRUE(proveCoverage(cell, disk));

    CellRays bad = cell;
    bad.delta[2] = -0.01;
    EXPECT_FALSE(proveCoverage(bad, disk));
    bad = cell;
    bad.centre[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(proveCoverage(bad, disk));
    bad = cell;
    bad.fp.back = bad.fp.front;
    EXPECT_FALSE(proveCoverage(bad, disk));

    FaceGeometry face = disk;
    face.radius = 0.0;
    EXPECT_FALSE(proveCoverage(cell, face));
    face = disk;
    face.normal = Vec3(0.0);
    EXPECT_FALSE(proveCoverage(cell, face));
    face.kind = FaceGeometry::Kind::ConvexPolygon;
    face.normal = Vec3(0, 0, 1);
    face.vertices = {Vec3(-1, -1, 0), Vec3(1, -1, 0)};
    EXPECT_FALSE(proveCoverage(cell, face));
    face.kind = FaceGeometry::Kind::Sphere;
    face.radius = -1.0;
    EXPECT_FALSE(proveCoverage(cell, face));
}

TEST(Coverage, CellLineFollowsTheFacePairCoordinates) {
    const FacePair fp = facePair(1, -1, 3.0, -2.0);  // −y: u = z, v = x
    const Ray l = fromCoords(fp, {0.5, -1.0, 2.0, 4.0});
    EXPECT_EQ(l.origin, Vec3(-1.0, 3.0, 0.5));
    EXPECT_EQ(l.origin + l.dir, Vec3(4.0, -2.0, 2.0));
    CellRays cell;
    cell.fp = fp;
    cell.centre = {1, 2, 3, 4};
    cell.delta = {0.5, 0.25, 0.125, 1};
    EXPECT_EQ(cellCorner(cell, 0), (RayCoords{0.5, 1.75, 2.875, 3}));
    EXPECT_EQ(cellCorner(cell, 0b1010), (RayCoords{0.5, 2.25, 2.875, 5}));
}

}  // namespace
}  // namespace irt
