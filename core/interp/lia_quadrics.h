// SPDX-License-Identifier: MIT
//
// The hit of a bundle of rays on a quadric face described in its object's local space
// (FaceGeometry::Kind::LocalQuadric: the unit sphere, the side of the unit cylinder or of a
// cone, under any affine transform) and on an elliptic cap (Kind::Ellipse), written over a
// generic arithmetic as interp/lia_geometry.h is (linear intervals over a cell, or plain
// intervals); lia_geometry.h's intersectFace and provePointOnFace dispatch here.
//
// The world lines o + t·I go to local space by the shape's inverse matrix, as
// Shape::intersect takes them: the map is affine, so the local lines are still affine in the
// cell's coordinates (exact in linear intervals up to rounding) and t is the same parameter
// in both spaces. On the local line o + t·d the surface g = 0 is a quadratic in t,
//   g(t) = A t² + 2B t + C,
//   sphere   g = x² + y² + z² − 1,  cylinder g = x² + y² − 1,
//   cone     g = x² + y² − R²,  R = 1 + s·z,  s = k − 1 (k = coneParam),
// and with u = (o_x, o_y, r0), v = (d_x, d_y, rd) where r0 = 1 + s·o_z, rd = s·d_z (the
// sphere: u = o, v = d, Euclidean), A = ⟨v, v⟩, B = ⟨u, v⟩, C = ⟨u, u⟩ for the form
// ⟨a, b⟩ = a_x b_x + a_y b_y − a_z b_z (cone; + for the sphere), and the reduced
// discriminant D = B² − A·C is, by Lagrange's identity (for the cone in that signature),
//   D = (u_y v_z − u_z v_y)² + (u_z v_x − u_x v_z)² ∓ (u_x v_y − u_y v_x)²
// (minus for the cone; the sphere's D = A − |o × d|²), which avoids the cancellation of
// B² − A·C in the arithmetic. D > 0 over the cell keeps two distinct real roots, each smooth.
// g'(t) = 2(A t + B) is −2√D at the root
//   t_enter = (−B − √D)/A = C/(√D − B)
// (the second form also holds where A = 0, a cone line parallel to a generator, and is
// preferred), and +2√D at t_leave = (√D − B)/A = C/(−B − √D). So the line goes from g > 0 to
// g < 0 at t_enter, whatever the sign of A.
//
// Why t_enter is the solid's first hit (coverage, interp/coverage.h). Each solid is convex:
// the ball; the cylinder x² + y² ≤ 1, 0 ≤ z ≤ 1; the cone x² + y² ≤ R², R ≥ 0, 0 ≤ z ≤ 1,
// which is {√(x² + y²) ≤ 1 + s·z, 0 ≤ z ≤ 1}, a sublevel set of a convex function on a slab
// (geometry/quadrics.cpp coneSpan computes exactly this set); affine maps keep convexity and
// the order of points along a line. Let p be the hit at t_enter, and suppose (onLocalQuadricFace)
// 0 < z < 1 there. Then, for the cone, R = 1 + s·z ≥ min(1, k) > 0 when k > 0, and
// R = 1 − z > 0 when k = 0: p is on the nappe that bounds the solid (not the mirrored one),
// and (x, y) ≠ 0. Near p the constraints z ≥ 0, z ≤ 1 and R ≥ 0 are slack, so near p the
// solid is {g ≤ 0} and its outward normal is ∇g ≠ 0 (∇g = 2(x, y, −s·R) for the cone, the
// local normal of geometry/quadrics.cpp coneSurface times 2R). A convex set lies in the
// closed half-space behind its tangent plane at a smooth boundary point:
// K ⊂ {q : ∇g·(q − p) ≤ 0}. The line's points before p are p + τ·d with τ < 0, and
// ∇g·(τ·d) = τ·g'(t_enter) = −2τ√D > 0 (g' = ∇g·d along the line): outside K. So no point of the
// solid, and in particular no cap, comes before p on the line: p is its first meeting with the
// solid, and it is on the side (not on a cap, by 0 < z < 1). The leaving root is likewise the last
// point of the solid on the line (points after it are outside), hence a bundle that starts
// inside the solid leaves it there.
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include "geometry/face_geometry.h"
#include "interval/linear_interval.h"

namespace irt::lia {

/// The local z of a side's hit must keep this far from the rims z = 0 and z = 1 (local
/// units, where the side is 1 tall), and an ellipse's local radius² below (1 − this)·r²: the
/// renderer's own intersection (local space, rounded) then agrees on the face.
inline constexpr double kLocalFaceMargin = 1e-9;
/// D must exceed this times |d|²·(1 + |o|²) (local), so that the renderer's rounded
/// discriminant is positive too.
inline constexpr double kLocalDiscMargin = 1e-12;

namespace quadric_detail {

template <typename T>
using Q3 = std::array<T, 3>;

template <typename T>
T sqr3(const Q3<T>& a) {
    return sqr(a[0]) + sqr(a[1]) + sqr(a[2]);
}
/// inv·p (+ inv's translation when `point`): world to local as Shape::intersect computes it.
template <typename T>
Q3<T> toLocal(const glm::dmat4& inv, const Q3<T>& p, bool point) {
    Q3<T> r{p[0] * inv[0][0], p[0] * inv[0][1], p[0] * inv[0][2]};
    for (int j = 0; j < 3; ++j) {
        r[j] = r[j] + p[1] * inv[1][j] + p[2] * inv[2][j];
        if (point)
            r[j] = r[j] + inv[3][j];
    }
    return r;
}
inline bool finiteMatrix(const glm::dmat4& m) {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (!std::isfinite(m[i][j]))
                return false;
    return true;
}

}  // namespace quadric_detail

/// A bundle's hit on a LocalQuadric surface: the ray parameter, the local and world points
/// and the world unit normal turned to face the rays (outward for the entering root,
/// inward for the leaving one).
template <typename A>
struct QuadricHit {
    typename A::T t;
    std::array<typename A::T, 3> local;
    std::array<typename A::T, 3> p;
    std::array<typename A::T, 3> n;
};

/// The hit of every line origin + t·dir (world) on the face's local surface: the entering
/// root when `inside` is false, the leaving root when true. Whether the hit lies on the face
/// (0 < z < 1 for a side) is onLocalQuadricFace's question. nullopt with *why set where the
/// lines may miss or touch the surface, or the arithmetic cannot follow.
template <typename A>
std::optional<QuadricHit<A>> intersectLocalQuadric(const std::array<typename A::T, 3>& origin,
                                                   const std::array<typename A::T, 3>& dir,
                                                   const FaceGeometry& face, bool inside,
                                                   const char** why) {
    using T = typename A::T;
    using namespace quadric_detail;
    auto refuse = [&](const char* w) {
        *why = w;
        return std::optional<QuadricHit<A>>();
    };
    const glm::dmat4& inv = face.toWorld.inverseMatrix();
    const bool cone = face.quadric == FaceGeometry::Quadric::Cone;
    if (face.kind != FaceGeometry::Kind::LocalQuadric || !finiteMatrix(inv) ||
        (cone && !(face.coneParam >= 0.0 && std::isfinite(face.coneParam))))
        return refuse("unsupported face");
    const Q3<T> o = toLocal(inv, origin, true);
    const Q3<T> d = toLocal(inv, dir, false);
    const double s = cone ? face.coneParam - 1.0 : 0.0;

    std::optional<T> a, b, c, disc;
    switch (face.quadric) {
        case FaceGeometry::Quadric::Sphere: {
            a = sqr3(d);
            b = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
            c = sqr3(o) - 1.0;
            const Q3<T> w{o[1] * d[2] - o[2] * d[1], o[2] * d[0] - o[0] * d[2],
                          o[0] * d[1] - o[1] * d[0]};
            disc = *a - sqr3(w);
            break;
        }
        case FaceGeometry::Quadric::Cylinder:
            a = sqr(d[0]) + sqr(d[1]);
            b = o[0] * d[0] + o[1] * d[1];
            c = sqr(o[0]) + sqr(o[1]) - 1.0;
            disc = *a - sqr(o[0] * d[1] - o[1] * d[0]);
            break;
        case FaceGeometry::Quadric::Cone: {
            const T r0 = o[2] * s + 1.0, rd = d[2] * s;
            a = sqr(d[0]) + sqr(d[1]) - sqr(rd);
            b = o[0] * d[0] + o[1] * d[1] - r0 * rd;
            c = sqr(o[0]) + sqr(o[1]) - sqr(r0);
            disc = sqr(o[1] * rd - r0 * d[1]) + sqr(r0 * d[0] - o[0] * rd) -
                   sqr(o[0] * d[1] - o[1] * d[0]);
            break;
        }
    }
    const Interval dr = A::range(*disc);
    const double scale =
        A::range(sqr3(d)).upper() * (1.0 + A::range(sqr3(o)).upper());  // finite if bounded
    if (!A::isBounded(*disc) || !std::isfinite(scale) || !dr.isAbove(kLocalDiscMargin * scale))
        return refuse("silhouette");
    const T root = sqrt(*disc);
    auto nonzero = [](const Interval& r) { return r.isBounded() && !r.containsZero(); };
    std::optional<T> t;
    if (!inside) {
        const T den = root - *b;
        if (nonzero(A::range(den)))
            t = *c * A::inverse(den);
        else if (nonzero(A::range(*a)))
            t = (-*b - root) * A::inverse(*a);
    } else {
        const T den = -*b - root;
        if (nonzero(A::range(*a)))
            t = (root - *b) * A::inverse(*a);
        else if (nonzero(A::range(den)))
            t = *c * A::inverse(den);
    }
    if (!t || !A::isBounded(*t))
        return refuse("silhouette");

    const Q3<T> local{o[0] + d[0] * *t, o[1] + d[1] * *t, o[2] + d[2] * *t};
    const Q3<T> p{origin[0] + dir[0] * *t, origin[1] + dir[1] * *t, origin[2] + dir[2] * *t};
    // The local outward normal ∇g/2 (any positive multiple will do: it is normalised in
    // world space), then to world by the inverse transpose as Transform::normal does:
    // component i = Σ_j inv[i][j]·n_j.
    auto worldNormal = [&](int i) {
        const T xy = local[0] * inv[i][0] + local[1] * inv[i][1];
        if (face.quadric == FaceGeometry::Quadric::Sphere)
            return xy + local[2] * inv[i][2];
        if (cone)
            return xy - (local[2] * s + 1.0) * (s * inv[i][2]);
        return xy;
    };
    const Q3<T> n{worldNormal(0), worldNormal(1), worldNormal(2)};
    const T n2 = sqr3(n);
    if (!A::isBounded(n2) || !A::range(n2).isAbove(0.0))
        return refuse("normal");
    const T k = rsqrt(n2);
    const double sign = inside ? -1.0 : 1.0;
    QuadricHit<A> out{*t, local, p, {n[0] * k * sign, n[1] * k * sign, n[2] * k * sign}};
    return out;
}

/// Whether every local point of a LocalQuadric's surface provably lies on the face: a
/// sphere's surface is its face; a side needs kLocalFaceMargin < z < 1 − kLocalFaceMargin
/// (which also puts a cone's point on the solid's nappe, R > 0: see the top of this file).
template <typename A>
bool onLocalQuadricFace(const std::array<typename A::T, 3>& local, const FaceGeometry& face) {
    if (face.kind != FaceGeometry::Kind::LocalQuadric)
        return false;
    if (face.quadric == FaceGeometry::Quadric::Sphere)
        return true;
    const Interval z = A::range(local[2]);
    return z.isBounded() && z.isAbove(kLocalFaceMargin) && z.isBelow(1.0 - kLocalFaceMargin);
}

/// The same for world points of the surface (taken to local space first).
template <typename A>
bool provePointOnLocalQuadric(const std::array<typename A::T, 3>& p, const FaceGeometry& face) {
    if (!quadric_detail::finiteMatrix(face.toWorld.inverseMatrix()))
        return false;
    return onLocalQuadricFace<A>(quadric_detail::toLocal(face.toWorld.inverseMatrix(), p, true),
                                 face);
}

/// Whether every world point p of an Ellipse's plane provably lies strictly inside it: its
/// local x² + y² < (1 − kLocalFaceMargin)·localRadius², as Shape::intersect tests a disk.
template <typename A>
bool provePointOnEllipse(const std::array<typename A::T, 3>& p, const FaceGeometry& face) {
    const glm::dmat4& inv = face.toWorld.inverseMatrix();
    if (face.kind != FaceGeometry::Kind::Ellipse || !quadric_detail::finiteMatrix(inv) ||
        !(face.localRadius > 0.0) || !std::isfinite(face.localRadius))
        return false;
    const auto local = quadric_detail::toLocal(inv, p, true);
    const Interval r2 = A::range(sqr(local[0]) + sqr(local[1]));
    const double limit = (1.0 - kLocalFaceMargin) * face.localRadius * face.localRadius;
    return r2.isBounded() && r2.isBelow(limit);
}

}  // namespace irt::lia
