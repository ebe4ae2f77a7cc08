// SPDX-License-Identifier: MIT
#include "interp/radiance_bound.h"

#include <algorithm>
#include <cmath>

#include "render/shading.h"

namespace irt {
namespace {

// One generic expression, evaluated over two number types: LinearInterval (the bound) and
// Interval (the constant-interval comparison of Fig. 16). Every operation used is
// containment-preserving for both types (interval.h, linear_interval.h); the only extra
// requirements are the strict-sign checks below, each one a precondition of an operation
// (a reciprocal, a square root, Ward's exponential) or of the base tracer's formula being
// smooth over the cell (the max(0, ·) clamps of shading.h never act).

/// Linear interval arithmetic over the cell's domain.
struct LinearArith {
    using T = LinearInterval;
    LinearDomain domain;
    T constant(const Interval& v) const { return T::constant(domain, v); }
    /// coordinate i = centre + x_i.
    T coordinate(int i, double centre) const { return T::variable(domain, i) + centre; }
    static Interval range(const T& f) { return f.range(); }
    static bool isBounded(const T& f) { return f.isBounded(); }
    static T inverse(const T& f) { return reciprocalTaylor(f); }
};

/// Plain intervals over the whole cell.
struct PlainArith {
    using T = Interval;
    RayCoords delta;
    T constant(const Interval& v) const { return v; }
    T coordinate(int i, double centre) const {
        return Interval(centre) + Interval::symmetric(delta[i]);
    }
    static Interval range(const T& f) { return f; }
    static bool isBounded(const T& f) { return f.isBounded(); }
    static T inverse(const T& f) { return reciprocal(f); }
};

template <typename T>
using V3 = std::array<T, 3>;

template <typename T>
V3<T> add(const V3<T>& a, const V3<T>& b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <typename T>
V3<T> sub(const V3<T>& a, const V3<T>& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <typename T, typename S>
V3<T> scale(const V3<T>& a, const S& s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}
template <typename T>
T dot(const V3<T>& a, const V3<T>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/// |a|², tighter than dot(a, a).
template <typename T>
T norm2(const V3<T>& a) {
    return sqr(a[0]) + sqr(a[1]) + sqr(a[2]);
}
template <typename T>
V3<T> cross(const V3<T>& a, const V3<T>& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <typename A>
V3<typename A::T> constantVec(const A& ar, const Vec3& v) {
    return {ar.constant(Interval(v.x)), ar.constant(Interval(v.y)), ar.constant(Interval(v.z))};
}

template <typename T>
struct LocalRadiance {
    const char* why = nullptr;  ///< set when not bounded
    std::array<std::optional<T>, 3> radiance;
    std::optional<V3<T>> hit;
};

/// Ambient + Σ_lights colour·(ρ_d·N·L + ρ_s·Ward)·falloff over the cell, mirroring
/// WhittedTracer::shadeLocal with N turned to face −I as WhittedTracer::radiance does.
template <typename A>
LocalRadiance<typename A::T> evaluate(const A& ar, const CellRays& cell, const FaceGeometry& face,
                                      const LocalShading& sh) {
    using T = typename A::T;
    LocalRadiance<T> out;
    auto refuse = [&](const char* why) {
        out.why = why;
        return out;
    };
    const FacePair& fp = cell.fp;

    // The line: o on the front face, I = q − o to the back-face point; both affine in x.
    V3<T> o = constantVec(ar, Vec3(0.0));
    V3<T> q = o;
    o[fp.axis] = ar.constant(Interval(fp.front));
    o[fp.u] = ar.coordinate(0, cell.centre[0]);
    o[fp.v] = ar.coordinate(1, cell.centre[1]);
    q[fp.axis] = ar.constant(Interval(fp.back));
    q[fp.u] = ar.coordinate(2, cell.centre[2]);
    q[fp.v] = ar.coordinate(3, cell.centre[3]);
    V3<T> dir = sub(q, o);
    dir[fp.axis] = ar.constant(Interval(fp.back) - Interval(fp.front));  // no dependency

    // The hit point p = o + t·I with the exact t, and the shading normal N (facing −I).
    std::optional<V3<T>> p, n;
    if (face.kind == FaceGeometry::Kind::Sphere) {
        // |w + tI|² = r², w = o − s: t = (−B − √D)/A = C/(√D − B) with A = I·I, B = w·I,
        // C = w·w − r², D = B² − AC = r²A − |w × I|² (coverage.cpp). D > 0 is needed for
        // the root to exist and be smooth. The second form of t is the first times
        // (√D − B)/(√D − B), an identity wherever √D − B ≠ 0; it is > 0 for every line that
        // meets the sphere ahead of o (t1 + t2 = −2B/A > 0 makes B < 0), and it is checked.
        // N = (p − s)/r is the outward normal, which faces −I at the near (entering) root:
        // there N·I = (A t1 + B)/r = −√D/r < 0, so N·V > 0 and the diffuse term needs no
        // separate N·V check (for planes N is turned to face −I and n·I ≠ 0 is checked).
        if (!(face.radius > 0.0) || !std::isfinite(face.radius))
            return refuse("unsupported face");
        const Interval r(face.radius);
        const V3<T> w = sub(o, constantVec(ar, face.center));
        const V3<T> wxI = cross(w, dir);
        const T disc = norm2(dir) * sqr(r) - norm2(wxI);
        if (!A::isBounded(disc) || !A::range(disc).isAbove(0.0))
            return refuse("silhouette");
        const T den = sqrt(disc) - dot(w, dir);
        if (!A::range(den).isAbove(0.0))
            return refuse("silhouette");
        const T t = (norm2(w) - sqr(r)) * A::inverse(den);
        const V3<T> rel = add(w, scale(dir, t));
        p = add(constantVec(ar, face.center), rel);
        n = scale(rel, reciprocal(r));
    } else {
        const bool polygon = face.kind == FaceGeometry::Kind::ConvexPolygon;
        if (polygon ? face.vertices.empty() : !(face.radius > 0.0))
            return refuse("unsupported face");
        const Vec3& nf = face.normal;
        const V3<T> nv = constantVec(ar, nf);
        const T nI = dot(nv, dir);
        const Interval nIRange = A::range(nI);
        if (!nIRange.isBounded() || nIRange.containsZero())
            return refuse("grazing");
        // t = n·(P0 − o)/(n·I): n·I is affine and keeps one sign, so its reciprocal is smooth.
        const Vec3& p0 = polygon ? face.vertices[0] : face.center;
        const T t =
            (ar.constant(Interval(nf.x) * p0.x + Interval(nf.y) * p0.y + Interval(nf.z) * p0.z) -
             dot(nv, o)) *
            A::inverse(nI);
        p = add(o, scale(dir, t));
        n = constantVec(ar, nIRange.isBelow(0.0) ? nf : -nf);
    }
    const V3<T>& N = *n;
    const V3<T>& P = *p;
    out.hit = P;

    // The unit incident direction; V = −I.
    const T dirNorm2 = norm2(dir);
    const V3<T> I = scale(dir, rsqrt(dirNorm2));
    const T nDotV = -dot(N, I);

    const bool specular = sh.specular.x > 0.0 || sh.specular.y > 0.0 || sh.specular.z > 0.0;
    if (specular && !(sh.roughness > 0.0 && std::isfinite(sh.roughness)))
        return refuse("roughness");
    if (specular && !A::range(nDotV).isAbove(0.0))
        return refuse("viewer");

    std::array<T, 3> total{ar.constant(Interval(sh.ambient.x) * sh.diffuse.x),
                           ar.constant(Interval(sh.ambient.y) * sh.diffuse.y),
                           ar.constant(Interval(sh.ambient.z) * sh.diffuse.z)};
    for (const Light& light : sh.litLights) {
        V3<T> L = constantVec(ar, light.toLight);
        std::optional<T> falloff;
        if (light.type == LightDesc::Type::Point) {
            const V3<T> d = sub(constantVec(ar, light.position), P);
            const T d2 = norm2(d);
            if (!A::range(d2).isAbove(0.0))
                return refuse("light on surface");
            L = scale(d, rsqrt(d2));
            if (light.inverseSquare)
                falloff = A::inverse(d2);
        }
        // The base tracer drops a light where N·L ≤ 0: a kink unless N·L > 0 over the cell.
        const T nDotL = dot(N, L);
        if (!A::range(nDotL).isAbove(0.0))
            return refuse("terminator");
        T diffuseTerm = nDotL;
        std::optional<T> specularTerm;
        if (specular) {
            // Ward: exp((1 − 1/(N·H)²)/σ²)/(4σ²)·√(N·L/N·V), H = (L − I)/|L − I|. With N·L > 0
            // and N·V > 0, N·(L − I) > 0, so N·H > 0; the checks confirm it over the cell.
            const V3<T> h = sub(L, I);
            const T h2 = norm2(h);
            if (!A::range(h2).isAbove(0.0))
                return refuse("highlight");
            const T nDotH = dot(N, scale(h, rsqrt(h2)));
            if (!A::range(nDotH).isAbove(0.0))
                return refuse("highlight");
            const T ratio = nDotL * A::inverse(nDotV);
            if (!A::range(ratio).isAbove(0.0))
                return refuse("viewer");
            const Interval sigma(sh.roughness);
            specularTerm =
                wardExponential(nDotH, sh.roughness) * sqrt(ratio) * reciprocal(sqr(sigma) * 4.0);
        }
        if (falloff) {
            diffuseTerm = diffuseTerm * *falloff;
            if (specularTerm)
                specularTerm = *specularTerm * *falloff;
        }
        for (int ch = 0; ch < 3; ++ch) {
            const Interval lc(light.color[ch]);
            total[ch] = total[ch] + diffuseTerm * (lc * sh.diffuse[ch]);
            if (specularTerm)
                total[ch] = total[ch] + *specularTerm * (lc * sh.specular[ch]);
        }
    }
    for (int ch = 0; ch < 3; ++ch) {
        if (!A::isBounded(total[ch]))
            return refuse("overflow");
        out.radiance[ch] = total[ch];
    }
    return out;
}

/// A relative pad for a box of points computed in double from inputs of size `scale`:
/// far above the few ulps of rounding in fromCoords and the plane intersection.
constexpr double kHitPad = 1e-9;

/// The box of the 16 exact corner hits on the face's plane, padded for rounding. Every hit
/// of the cell lies in their convex hull (coverage.cpp) when n·I keeps one strict sign.
Bounds3 planarCornerBox(const CellRays& cell, const FaceGeometry& face) {
    const Vec3& n = face.normal;
    const Vec3& p0 =
        face.kind == FaceGeometry::Kind::ConvexPolygon ? face.vertices[0] : face.center;
    Bounds3 box;
    double size = 0.0;
    for (int i = 0; i < 16; ++i) {
        const Ray line = fromCoords(cell.fp, cellCorner(cell, i));
        const double t = glm::dot(n, p0 - line.origin) / glm::dot(n, line.dir);
        const Vec3 p = line.at(t);
        box.extend(p);
        for (int k = 0; k < 3; ++k)
            size = std::max({size, std::abs(p[k]), std::abs(line.origin[k]), std::abs(p0[k])});
    }
    const Vec3 pad(kHitPad * size);
    return {box.lo - pad, box.hi + pad};
}

/// Finite centre, finite Δ ≥ 0 (the LinearDomain would throw otherwise).
bool validCell(const CellRays& cell) {
    for (int i = 0; i < 4; ++i)
        if (!(cell.delta[i] >= 0.0) || !std::isfinite(cell.delta[i]) ||
            !std::isfinite(cell.centre[i]))
            return false;
    return std::isfinite(cell.fp.front) && std::isfinite(cell.fp.back);
}

}  // namespace

CellBound boundLocalRadiance(const CellRays& cell, const FaceGeometry& face,
                             const LocalShading& shading) {
    CellBound bound;
    if (!validCell(cell)) {
        bound.why = "invalid cell";
        return bound;
    }
    const LinearArith ar{LinearDomain(cell.delta)};
    const LocalRadiance<LinearInterval> r = evaluate(ar, cell, face, shading);
    if (r.why) {
        bound.why = r.why;
        return bound;
    }

    bound.axisError.fill(0.0);
    for (int ch = 0; ch < 3; ++ch) {
        const LinearInterval& f = *r.radiance[ch];
        bound.range[ch] = f.range();
        bound.error[ch] = f.errorBound();
        for (int i = 0; i < 4; ++i)
            bound.axisError[i] = std::max(bound.axisError[i], f.axisError(i));
    }

    // hitBounds: the range of p, intersected with a box known to hold every hit (the 16
    // corners' box for a plane, the sphere's bounding box).
    Bounds3 known;
    if (face.kind == FaceGeometry::Kind::Sphere) {
        for (int k = 0; k < 3; ++k) {
            known.lo[k] = (Interval(face.center[k]) - face.radius).lower();
            known.hi[k] = (Interval(face.center[k]) + face.radius).upper();
        }
    } else {
        known = planarCornerBox(cell, face);
    }
    for (int k = 0; k < 3; ++k) {
        const Interval pk = (*r.hit)[k].range();
        bound.hitBounds.lo[k] = std::max(known.lo[k], pk.lower());
        bound.hitBounds.hi[k] = std::min(known.hi[k], pk.upper());
    }
    if (bound.hitBounds.isEmpty())  // both boxes hold every hit; only rounding could do this
        bound.hitBounds = known;
    bound.bounded = true;
    return bound;
}

std::optional<std::array<Interval, 3>> intervalLocalRadiance(const CellRays& cell,
                                                             const FaceGeometry& face,
                                                             const LocalShading& shading) {
    if (!validCell(cell))
        return std::nullopt;
    const PlainArith ar{cell.delta};
    const LocalRadiance<Interval> r = evaluate(ar, cell, face, shading);
    if (r.why)
        return std::nullopt;
    return std::array<Interval, 3>{*r.radiance[0], *r.radiance[1], *r.radiance[2]};
}

bool withinTolerance(const CellBound& bound, double epsilon) {
    constexpr double kTau = 1.0 / 255.0;
    if (!bound.bounded || !(epsilon > 0.0))
        return false;
    for (int ch = 0; ch < 3; ++ch) {
        // Rounded down so that a rounding of the product cannot accept a cell.
        const double allowed = nextDown(epsilon * std::max(bound.range[ch].lower(), kTau));
        if (!(bound.error[ch] <= allowed))
            return false;
    }
    return true;
}

}  // namespace irt
