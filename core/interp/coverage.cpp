// SPDX-License-Identifier: MIT
#include "interp/coverage.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/shape.h"
#include "interp/lia_geometry.h"
#include "interp/shaft.h"

namespace irt {
namespace {

// Why the 16 corners decide a planar convex face. Fix the plane n·p = n·P0 and write, for
// the line through o (front face) and q (back face), w(o, q) = n·(q − o) = n·I. Where
// w ≠ 0 the line meets the plane once, at
//   p(o, q) = o + t·(q − o),  t = n·(P0 − o)/w,
// i.e. w·p = (n·q − n·P0)·o + (n·P0 − n·o)·q.
// For a fixed q the right-hand side is affine in o, and so is w: o ↦ p is a projective
// (linear-fractional) map P(o) = (A·o + b)/w(o). For o = Σ_j λ_j o_j, a convex combination,
// w(o) = Σ_j λ_j w(o_j) and
//   P(o) = Σ_j λ_j w(o_j)·P(o_j) / Σ_j λ_j w(o_j) = Σ_j λ'_j P(o_j),
//   λ'_j = λ_j w(o_j) / Σ_k λ_k w(o_k),
// and the λ'_j are ≥ 0 and sum to 1 as long as every w(o_j) has the same strict sign. The
// same holds with the roles of o and q exchanged (for a fixed o, q ↦ p is projective with the
// same denominator w). A cell's rays are o in a rectangle R_f = conv{o_1..o_4} and q in a
// rectangle R_b = conv{q_1..q_4}; applying the identity in o and then in q:
//   p(o, q) = Σ_j λ'_j p(o_j, q) = Σ_j Σ_l λ'_j μ'_jl p(o_j, q_l),
// a convex combination of the 16 corner hits. Each step needs w of one strict sign on the
// points it combines; w = n·I is affine in (a, b, c, d) over the box, so it keeps one strict
// sign over the whole cell iff it does at the 16 corners, which is what the linear interval
// of n·I (exact for an affine function up to rounding) proves. A convex face holding the 16
// corner hits therefore holds every hit of the cell.
//
// Which hit is first. A lone polygon or disk is its object's only face. A face of a convex
// solid with outward normal n is the solid's entry point along a line exactly when n·I < 0
// there: a line meets a convex solid in one segment, entering through the faces with
// n·I < 0 and leaving through those with n·I > 0, so an entering hit is the first. Hence
// `solidFace` requires n·I < 0 over the cell.
//
// Rounding. The corner hits are computed in interval arithmetic from interval corner
// coordinates, so the exact hit of the exact corner is inside the computed box, and each is
// required inside the face with a relative margin of 1e-9 of the face's size: that margin
// absorbs the difference between this world-space description and the renderer's own
// intersection code (object space, then transformed), which are equal only up to rounding.
constexpr double kInsideMargin = 1e-9;

using IVec3 = std::array<Interval, 3>;

IVec3 toInterval(const Vec3& v) {
    return {Interval(v.x), Interval(v.y), Interval(v.z)};
}
Interval dot(const Vec3& a, const IVec3& b) {
    return b[0] * a.x + b[1] * a.y + b[2] * a.z;
}
IVec3 sub(const IVec3& a, const IVec3& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
IVec3 cross(const IVec3& a, const IVec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Intervals holding the exact front- and back-face points of corner `i`.
void cornerPoints(const CellRays& cell, int i, IVec3* o, IVec3* q) {
    const FacePair& fp = cell.fp;
    std::array<Interval, 4> x;
    for (int j = 0; j < 4; ++j) {
        const Interval c(cell.centre[j]), d(cell.delta[j]);
        x[j] = (i >> j) & 1 ? c + d : c - d;
    }
    (*o)[fp.axis] = Interval(fp.front);
    (*o)[fp.u] = x[0];
    (*o)[fp.v] = x[1];
    (*q)[fp.axis] = Interval(fp.back);
    (*q)[fp.u] = x[2];
    (*q)[fp.v] = x[3];
}

/// n·I over the cell as a linear interval: affine in x, so its range is exact up to rounding.
Interval normalDotDirRange(const CellRays& cell, const Vec3& n) {
    const LinearDomain dom(cell.delta);
    const FacePair& fp = cell.fp;
    std::array<LinearInterval, 3> dir{LinearInterval::constant(dom, Interval()),
                                      LinearInterval::constant(dom, Interval()),
                                      LinearInterval::constant(dom, Interval())};
    dir[fp.axis] = LinearInterval::constant(dom, Interval(fp.back) - Interval(fp.front));
    dir[fp.u] = (LinearInterval::variable(dom, 2) + cell.centre[2]) -
                (LinearInterval::variable(dom, 0) + cell.centre[0]);
    dir[fp.v] = (LinearInterval::variable(dom, 3) + cell.centre[3]) -
                (LinearInterval::variable(dom, 1) + cell.centre[1]);
    return (dir[0] * n.x + dir[1] * n.y + dir[2] * n.z).range();
}

bool planarCoverage(const CellRays& cell, const FaceGeometry& face) {
    const Vec3& n = face.normal;
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) || glm::dot(n, n) == 0.0)
        return false;
    const bool polygon = face.kind == FaceGeometry::Kind::ConvexPolygon;
    if (polygon ? face.vertices.size() < 3 : !(face.radius > 0.0))
        return false;

    const Interval nI = normalDotDirRange(cell, n);
    if (!nI.isBounded() || nI.containsZero() || (face.solidFace && !nI.isBelow(0.0)))
        return false;

    // The face's size, for the margin (a heuristic scale, so plain doubles).
    const Vec3 p0 = polygon ? face.vertices[0] : face.center;
    double size = 2.0 * face.radius;
    if (polygon)
        for (const Vec3& a : face.vertices)
            for (const Vec3& b : face.vertices) size = std::max(size, glm::length(a - b));
    if (!std::isfinite(size) || size <= 0.0)
        return false;
    const double margin = kInsideMargin * size;

    const Interval nP0 = dot(n, toInterval(p0));
    for (int i = 0; i < 16; ++i) {
        IVec3 o, q;
        cornerPoints(cell, i, &o, &q);
        const IVec3 dir = sub(q, o);
        const Interval t = (nP0 - dot(n, o)) / dot(n, dir);
        if (!t.isBounded())
            return false;
        const IVec3 p{o[0] + t * dir[0], o[1] + t * dir[1], o[2] + t * dir[2]};
        if (polygon) {
            // Inside a convex polygon: the edge functions g_j = n·(e_j × (p − v_j)) =
            // |n||e_j|·(signed distance of p to edge j) all share one strict sign.
            int sign = 0;
            const std::size_t count = face.vertices.size();
            for (std::size_t j = 0; j < count; ++j) {
                const Vec3& a = face.vertices[j];
                const Vec3& b = face.vertices[(j + 1) % count];
                const Interval g = dot(n, cross(toInterval(b - a), sub(p, toInterval(a))));
                const double m = margin * glm::length(b - a) * glm::length(n);
                const int s = g.isAbove(m) ? 1 : g.isBelow(-m) ? -1 : 0;
                if (s == 0 || (sign != 0 && s != sign))
                    return false;
                sign = s;
            }
        } else if (face.kind == FaceGeometry::Kind::Ellipse) {
            // Inside an ellipse: in local space, inside its circle with a relative margin.
            if (!lia::provePointOnEllipse<lia::PlainArith>(p, face))
                return false;
        } else {
            // Inside a disk: |p − centre|² < (r − margin)² (p lies in the disk's plane).
            const IVec3 rel = sub(p, toInterval(face.center));
            const Interval d2 = sqr(rel[0]) + sqr(rel[1]) + sqr(rel[2]);
            const double inner = face.radius - margin;
            if (!(inner > 0.0) || !d2.isBelow(nextDown(inner * inner)))
                return false;
        }
    }
    return true;
}

// A sphere (centre s, radius r) and the line o + t·I, w = o − s:
//   |w + t·I|² = r²  ⇔  A t² + 2B t + C = 0,  A = I·I, B = w·I, C = w·w − r²,
// with reduced discriminant D = B² − A·C = r²·A − |w × I|² (Lagrange's identity
// |w|²|I|² − (w·I)² = |w × I|², which avoids the cancellation of B² − A·C). D > 0 over the
// cell means every line crosses the sphere at two distinct points t1 < t2, and
// d/dt(|w + tI|² − r²) = 2(A t1 + B) = −2√D < 0 at t1: the line enters there (n·I < 0), and
// it is the line's first point on the sphere, the only face of its object.
// It remains to see that the cell's rays start outside, t1 ≥ 0. When the sphere lies within
// the slab between the front and back planes (always, for face pairs built from its bounds),
// every point of it has t ∈ [0, 1], because the line's k-coordinate is
// front + t·(back − front); so t1 ≥ 0. Otherwise the linear interval of
// t1 = C/(√D − B) (the same root, without cancellation) must have a range ≥ 0.
bool sphereCoverage(const CellRays& cell, const FaceGeometry& face) {
    const double r = face.radius;
    const Vec3& s = face.center;
    if (!(r > 0.0) || !std::isfinite(r) || !std::isfinite(s.x) || !std::isfinite(s.y) ||
        !std::isfinite(s.z))
        return false;
    const FacePair& fp = cell.fp;
    const LinearDomain dom(cell.delta);
    auto constant = [&](const Interval& v) { return LinearInterval::constant(dom, v); };
    std::array<LinearInterval, 3> w{constant({}), constant({}), constant({})};
    std::array<LinearInterval, 3> dir = w;
    const std::array<double, 3> sc{s.x, s.y, s.z};
    w[fp.axis] = constant(Interval(fp.front) - Interval(sc[fp.axis]));
    w[fp.u] = LinearInterval::variable(dom, 0) + (Interval(cell.centre[0]) - sc[fp.u]);
    w[fp.v] = LinearInterval::variable(dom, 1) + (Interval(cell.centre[1]) - sc[fp.v]);
    dir[fp.axis] = constant(Interval(fp.back) - Interval(fp.front));
    dir[fp.u] = (LinearInterval::variable(dom, 2) + cell.centre[2]) -
                (LinearInterval::variable(dom, 0) + cell.centre[0]);
    dir[fp.v] = (LinearInterval::variable(dom, 3) + cell.centre[3]) -
                (LinearInterval::variable(dom, 1) + cell.centre[1]);

    const LinearInterval a = sqr(dir[0]) + sqr(dir[1]) + sqr(dir[2]);
    const LinearInterval c0 = w[1] * dir[2] - w[2] * dir[1];
    const LinearInterval c1 = w[2] * dir[0] - w[0] * dir[2];
    const LinearInterval c2 = w[0] * dir[1] - w[1] * dir[0];
    const Interval r2 = sqr(Interval(r));
    const LinearInterval disc = a * r2 - (sqr(c0) + sqr(c1) + sqr(c2));
    if (!disc.isBounded() || !disc.range().isAbove(0.0))
        return false;

    const Interval lo = Interval(sc[fp.axis]) - r, hi = Interval(sc[fp.axis]) + r;
    const double slabLo = std::min(fp.front, fp.back), slabHi = std::max(fp.front, fp.back);
    if (lo.lower() >= slabLo && hi.upper() <= slabHi)
        return true;
    const LinearInterval b = w[0] * dir[0] + w[1] * dir[1] + w[2] * dir[2];
    const LinearInterval cc = sqr(w[0]) + sqr(w[1]) + sqr(w[2]) - r2;
    const LinearInterval t1 = cc * reciprocalTaylor(sqrt(disc) - b);
    return t1.isBounded() && t1.range().lower() >= 0.0;
}

// A LocalQuadric face (interp/lia_quadrics.h): the entering root of every line of the cell,
// in linear intervals, exists and is smooth (D > 0 with a margin), lies on the face
// (0 < z < 1 for a side, with a margin) and, by the convexity argument at the top of
// lia_quadrics.h, is then the line's first point on the solid and on its side. It remains
// that the cell's rays start outside, t ≥ 0: as for a round sphere, every point of the
// solid has t ∈ [0, 1] when its bounds lie within the slab between the front and back
// planes (always, for face pairs built from those bounds); otherwise the range of t must be
// ≥ 0.
bool quadricCoverage(const CellRays& cell, const FaceGeometry& face) {
    const lia::LinearArith ar{LinearDomain(cell.delta)};
    const lia::Bundle<lia::LinearArith> lines = lia::cellLines(ar, cell.fp, cell.centre);
    const char* why = nullptr;
    const auto hit =
        lia::intersectLocalQuadric<lia::LinearArith>(lines.origin, lines.dir, face, false, &why);
    if (!hit || !lia::onLocalQuadricFace<lia::LinearArith>(hit->local, face))
        return false;
    const FacePair& fp = cell.fp;
    const double slabLo = std::min(fp.front, fp.back), slabHi = std::max(fp.front, fp.back);
    if (!face.bounds.isEmpty() && face.bounds.lo[fp.axis] >= slabLo &&
        face.bounds.hi[fp.axis] <= slabHi)
        return true;
    return hit->t.isBounded() && hit->t.range().lower() >= 0.0;
}

}  // namespace

bool isValidCell(const CellRays& cell) {
    const FacePair& fp = cell.fp;
    if (fp.axis < 0 || fp.axis > 2 || fp.u < 0 || fp.u > 2 || fp.v < 0 || fp.v > 2 ||
        fp.u == fp.v || fp.u == fp.axis || fp.v == fp.axis || !(fp.front != fp.back) ||
        !std::isfinite(fp.front) || !std::isfinite(fp.back))
        return false;
    for (int i = 0; i < 4; ++i)
        if (!std::isfinite(cell.centre[i]) || !(cell.delta[i] >= 0.0) ||
            !std::isfinite(cell.delta[i]))
            return false;
    return true;
}

Bounds3 paddedForRounding(const Bounds3& b) {
    double size = 0.0;
    for (int k = 0; k < 3; ++k) size = std::max({size, std::abs(b.lo[k]), std::abs(b.hi[k])});
    const Vec3 pad(1e-9 * size);
    return {b.lo - pad, b.hi + pad};
}

Bounds3 planarCornerHitBox(const CellRays& cell, const FaceGeometry& face) {
    const Vec3& n = face.normal;
    const Vec3& p0 =
        face.kind == FaceGeometry::Kind::ConvexPolygon ? face.vertices[0] : face.center;
    Bounds3 box;
    double size = 0.0;
    for (int i = 0; i < 16; ++i) {
        const Ray line = fromCoords(cell.fp, cellCorner(cell, i));
        const Vec3 p = line.at(glm::dot(n, p0 - line.origin) / glm::dot(n, line.dir));
        box.extend(p);
        for (int k = 0; k < 3; ++k)
            size = std::max({size, std::abs(p[k]), std::abs(line.origin[k]), std::abs(p0[k])});
    }
    // The pad scales with the inputs' magnitude too, not only the hits'.
    const Vec3 pad(1e-9 * size);
    return {box.lo - pad, box.hi + pad};
}

Bounds3 faceHitBox(const FaceGeometry& face) {
    Bounds3 b;
    switch (face.kind) {
        case FaceGeometry::Kind::ConvexPolygon:
            for (const Vec3& v : face.vertices) b.extend(v);
            break;
        case FaceGeometry::Kind::Disk:
        case FaceGeometry::Kind::Sphere:
            b = {face.center - Vec3(face.radius), face.center + Vec3(face.radius)};
            break;
        case FaceGeometry::Kind::Ellipse:
        case FaceGeometry::Kind::LocalQuadric:
            b = face.bounds;
            break;
    }
    return paddedForRounding(b);
}

RayCoords cellCorner(const CellRays& cell, int i) {
    RayCoords x;
    for (int j = 0; j < 4; ++j)
        x[j] = (i >> j) & 1 ? cell.centre[j] + cell.delta[j] : cell.centre[j] - cell.delta[j];
    return x;
}

bool proveCoverage(const CellRays& cell, const FaceGeometry& face) {
    if (!isValidCell(cell))
        return false;
    switch (face.kind) {
        case FaceGeometry::Kind::ConvexPolygon:
        case FaceGeometry::Kind::Disk:
        case FaceGeometry::Kind::Ellipse:
            return planarCoverage(cell, face);
        case FaceGeometry::Kind::Sphere:
            return sphereCoverage(cell, face);
        case FaceGeometry::Kind::LocalQuadric:
            return quadricCoverage(cell, face);
    }
    return false;
}

// CSG coverage. The solid is a monotone boolean function S = F(M_1, .., M_n) of its convex
// leaves (union and intersection only, no complement), so along a line its membership at t
// is F of the leaves' memberships at t, and F can only grow when a leaf's membership does.
// Let every ray of the cell enter leaf L at p (t_p ≥ 0) through its face (proveCoverage:
// L is out on [0, t_p) and in just after p), and split the other leaves in two:
// - O, the leaves that miss every segment [o, p] (o the ray's front-face point): the
//   segments lie in the convex hull of the front rectangle and the hit box H, which the
//   shaft between them contains; a leaf whose bounds the shaft misses is out on [0, t_p]
//   and, being closed, just after p too;
// - I, the leaves whose interior holds p: H's 8 corners inside the convex leaf put H inside
//   it; such a leaf is in just after p (and in or out anywhere before).
// Before p: L = 0, O = 0, I arbitrary, so S ≤ F(L = 0, O = 0, I = 1). Just after p:
// S = F(L = 1, O = 0, I = 1). Both numbers are fixed by the tree alone, and the exact
// corner ray 0 reads them: it meets the same leaves in the same way, so if the tree's own
// intersection reports its first boundary crossing at L's face, the solid was out just before
// its p (F(0, 0, 1) = 0) and in just after (F(1, 0, 1) = 1). Then every ray of the cell
// is outside the solid on [0, t_p) and enters it at p, through L's face: the CSG's first
// hit. The margins (the shaft's slack, a gap of kCsgGap times the scene scale around the
// bounds, the corners' depth inside I leaves) keep the tree's rounded spans on the same
// side as the exact ones.
namespace {

constexpr double kCsgGap = 1e-9;

/// Whether the point lies inside the solid with a margin: a line through it spends
/// at least `margin` (in t, unit direction) on each side inside.
bool deepInside(const Shape& shape, const Vec3& q, double margin) {
    static const Vec3 kDirs[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const Vec3& d : kDirs) {
        SolidSpan s;
        if (!shape.span({q, d}, &s) || !(s.t0 < -margin && s.t1 > margin))
            return false;
    }
    return true;
}

}  // namespace

bool proveCsgCoverage(const CellRays& cell, const CsgTree& csg, int leaf, int face,
                      Bounds3* hitBox) {
    if (leaf < 0 || leaf >= csg.leafCount() || !isValidCell(cell))
        return false;
    const Shape& shape = csg.leaf(leaf);
    const auto geometry = shape.faceGeometry(face);
    if (!geometry || !proveCoverage(cell, *geometry))
        return false;

    // H: the range of the hit points, within the leaf's bounds (both hold every hit).
    const lia::LinearArith ar{LinearDomain(cell.delta)};
    const lia::Bundle<lia::LinearArith> lines = lia::cellLines(ar, cell.fp, cell.centre);
    const char* why = nullptr;
    const auto hit = lia::intersectFace(ar, lines, *geometry, false, &why);
    if (!hit)
        return false;
    const Bounds3 leafBounds = shape.worldBounds();
    const Bounds3 csgBounds = csg.worldBounds();
    double scale = 0.0;
    for (int k = 0; k < 3; ++k)
        scale = std::max({scale, std::abs(csgBounds.lo[k]), std::abs(csgBounds.hi[k])});
    const double gap = kCsgGap * scale;
    Bounds3 h;
    for (int k = 0; k < 3; ++k) {
        const Interval r = hit->p[k].range();
        h.lo[k] = std::max(r.lower(), leafBounds.lo[k] - gap) - gap;
        h.hi[k] = std::min(r.upper(), leafBounds.hi[k] + gap) + gap;
    }
    if (h.isEmpty() || !std::isfinite(h.lo.x + h.lo.y + h.lo.z + h.hi.x + h.hi.y + h.hi.z))
        return false;
    Bounds3 front;
    for (int i : {0, 15}) front.extend(fromCoords(cell.fp, cellCorner(cell, i)).origin);
    front.lo -= Vec3(gap);
    front.hi += Vec3(gap);
    const Shaft swept = Shaft::between(front, h);

    for (int m = 0; m < csg.leafCount(); ++m) {
        if (m == leaf)
            continue;
        const Bounds3 b = csg.leaf(m).worldBounds();
        const Bounds3 padded(b.lo - Vec3(gap), b.hi + Vec3(gap));
        if (!swept.mayIntersect(padded))
            continue;  // in O
        bool inside = true;
        for (int k = 0; k < 8 && inside; ++k) inside = deepInside(csg.leaf(m), h.corner(k), gap);
        if (!inside)
            return false;  // neither clear of the segments nor holding the hits
    }

    // The tree's truth values, read by the exact corner ray 0.
    SurfaceHit first;
    if (!csg.intersect(fromCoords(cell.fp, cellCorner(cell, 0)), 0.0, kInfinity, &first) ||
        first.leaf != leaf || first.face != csg.leafFaceOffset(leaf) + face)
        return false;
    if (hitBox)
        *hitBox = h;
    return true;
}

}  // namespace irt
