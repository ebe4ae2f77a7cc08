// SPDX-License-Identifier: MIT
//
// The geometry and shading of SPEC 4.2 written once over a generic number type: linear
// intervals over a linetree cell (the bound) or plain intervals over the whole cell (the
// constant-interval comparison of the paper's Fig. 16). Every function mirrors a step of
// the base tracer (render/whitted.cpp, render/shading.h) and refuses, with a short static
// reason, wherever the arithmetic cannot keep that step smooth over the cell: a reciprocal
// of something that may reach zero, a clamp that may act, a root that may vanish.
//
// The pieces: the arithmetic adaptors (LinearArith, PlainArith); 3-vectors of numbers; the
// hit of a bundle of rays on one face (intersectFace) and the proof that every hit lies on
// the face (provePointOnFace); the reflected and refracted directions of a bundle; and the
// local shading split as the base tracer computes it, diffuse weight and the rest, so that
// a texture can be applied after interpolation (SPEC 4.2, textures).
#pragma once

#include <array>
#include <optional>

#include "geometry/face_geometry.h"
#include "interp/lia_quadrics.h"
#include "interval/linear_interval.h"
#include "linetree/face_pair.h"
#include "render/scene.h"

namespace irt::lia {

/// Linear interval arithmetic over the cell's domain x ∈ Π[−Δ_i, Δ_i].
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
V3<T> negate(const V3<T>& a) {
    return {-a[0], -a[1], -a[2]};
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
/// The box of a vector's ranges.
template <typename A>
Bounds3 rangeBox(const V3<typename A::T>& v) {
    Bounds3 b;
    for (int k = 0; k < 3; ++k) {
        const Interval r = A::range(v[k]);
        b.lo[k] = r.lower();
        b.hi[k] = r.upper();
    }
    return b;
}
template <typename A>
bool isBounded(const V3<typename A::T>& v) {
    return A::isBounded(v[0]) && A::isBounded(v[1]) && A::isBounded(v[2]);
}

/// The lines of a linetree cell: o on the front face, dir = q − o to the back-face point;
/// both affine in x (interp/coverage.h).
template <typename A>
struct Bundle {
    V3<typename A::T> origin;
    V3<typename A::T> dir;  ///< not normalised
};

template <typename A>
Bundle<A> cellLines(const A& ar, const FacePair& fp, const RayCoords& centre) {
    using T = typename A::T;
    V3<T> o = constantVec(ar, Vec3(0.0));
    V3<T> q = o;
    o[fp.axis] = ar.constant(Interval(fp.front));
    o[fp.u] = ar.coordinate(0, centre[0]);
    o[fp.v] = ar.coordinate(1, centre[1]);
    q[fp.axis] = ar.constant(Interval(fp.back));
    q[fp.u] = ar.coordinate(2, centre[2]);
    q[fp.v] = ar.coordinate(3, centre[3]);
    V3<T> dir = sub(q, o);
    dir[fp.axis] = ar.constant(Interval(fp.back) - Interval(fp.front));  // no dependency
    return {o, dir};
}

/// Where a bundle meets a face: the point and the shading normal turned to face the
/// incoming rays (N·dir < 0), as WhittedTracer::shade turns it.
template <typename A>
struct SurfacePoint {
    V3<typename A::T> p;
    V3<typename A::T> n;
    /// Planar faces: whether the face's stored normal faces the rays (n = normal) or not
    /// (n = −normal). Spheres: whether the rays enter (outside) or leave (inside).
    bool frontSide = true;
    typename A::T t;  ///< the ray parameter of the hit (the distance for unit directions)
};

/// The hit of every ray of the bundle on the surface of `face` (its plane, or its sphere:
/// the entering root when `inside` is false, the leaving root when true), with the exact
/// parameter t of each ray. Whether the hit lies on the face itself is provePointOnFace's
/// question (or proveCoverage's, for a cell's own lines). nullopt with *why set when the
/// arithmetic cannot follow: a plane the rays may graze, a sphere they may miss or touch.
template <typename A>
std::optional<SurfacePoint<A>> intersectFace(const A& ar, const Bundle<A>& b,
                                             const FaceGeometry& face, bool inside,
                                             const char** why) {
    using T = typename A::T;
    auto refuse = [&](const char* w) {
        *why = w;
        return std::optional<SurfacePoint<A>>();
    };
    if (face.kind == FaceGeometry::Kind::LocalQuadric) {
        const auto q = intersectLocalQuadric<A>(b.origin, b.dir, face, inside, why);
        if (!q)
            return std::nullopt;
        return SurfacePoint<A>{q->p, q->n, !inside, q->t};
    }
    if (face.kind == FaceGeometry::Kind::Sphere) {
        // |w + tI|² = r², w = o − s: A = I·I, B = w·I, C = w·w − r², D = B² − AC =
        // r²A − |w × I|² (coverage.cpp). D > 0 keeps the roots real, apart and smooth.
        // Outside (entering): t = (−B − √D)/A = C/(√D − B), the second form an identity
        // wherever √D − B ≠ 0 (checked > 0: it is for every line meeting the sphere ahead of
        // o). N = (p − s)/r faces −I there (N·I = −√D/(r·|I|)). Inside (leaving, the far
        // root): t = (√D − B)/A and N = −(p − s)/r faces −I.
        if (!(face.radius > 0.0) || !std::isfinite(face.radius))
            return refuse("unsupported face");
        const Interval r(face.radius);
        const V3<T> w = sub(b.origin, constantVec(ar, face.center));
        const T disc = norm2(b.dir) * sqr(r) - norm2(cross(w, b.dir));
        if (!A::isBounded(disc) || !A::range(disc).isAbove(0.0))
            return refuse("silhouette");
        std::optional<T> t;
        if (!inside) {
            const T den = sqrt(disc) - dot(w, b.dir);
            if (!A::range(den).isAbove(0.0))
                return refuse("silhouette");
            t = (norm2(w) - sqr(r)) * A::inverse(den);
        } else {
            t = (sqrt(disc) - dot(w, b.dir)) * A::inverse(norm2(b.dir));
        }
        const V3<T> rel = add(w, scale(b.dir, *t));
        SurfacePoint<A> out{add(constantVec(ar, face.center), rel),
                            scale(rel, inside ? -reciprocal(r) : reciprocal(r)), !inside, *t};
        return out;
    }
    const bool polygon = face.kind == FaceGeometry::Kind::ConvexPolygon;
    if (polygon ? face.vertices.size() < 3 : !(face.radius > 0.0))
        return refuse("unsupported face");
    const Vec3& nf = face.normal;
    const V3<T> nv = constantVec(ar, nf);
    const T nI = dot(nv, b.dir);
    const Interval nIRange = A::range(nI);
    if (!nIRange.isBounded() || nIRange.containsZero())
        return refuse("grazing");
    // t = n·(P0 − o)/(n·I): n·I is affine (or at least bounded away from 0) and keeps one
    // sign, so its reciprocal is smooth.
    const Vec3& p0 = polygon ? face.vertices[0] : face.center;
    const T t =
        (ar.constant(Interval(nf.x) * p0.x + Interval(nf.y) * p0.y + Interval(nf.z) * p0.z) -
         dot(nv, b.origin)) *
        A::inverse(nI);
    const bool front = nIRange.isBelow(0.0);
    SurfacePoint<A> out{add(b.origin, scale(b.dir, t)), constantVec(ar, front ? nf : -nf), front,
                        t};
    return out;
}

/// Whether every point p (a point of the face's plane, or of its sphere) provably lies
/// strictly inside the face: a convex polygon's edge functions keep their signs, a disk's
/// |p − c|² < r². Spheres have one face, which every point of the sphere is on.
template <typename A>
bool provePointOnFace(const A& ar, const V3<typename A::T>& p, const FaceGeometry& face) {
    using T = typename A::T;
    switch (face.kind) {
        case FaceGeometry::Kind::Sphere:
            return true;
        case FaceGeometry::Kind::LocalQuadric:
            return provePointOnLocalQuadric<A>(p, face);
        case FaceGeometry::Kind::Ellipse:
            return provePointOnEllipse<A>(p, face);
        case FaceGeometry::Kind::Disk: {
            const T d2 = norm2(sub(p, constantVec(ar, face.center)));
            return A::isBounded(d2) &&
                   A::range(d2).isBelow(face.radius * face.radius * (1 - 1e-12));
        }
        case FaceGeometry::Kind::ConvexPolygon: {
            // Counter-clockwise seen from the side `normal` points to: inside means
            // ((v_{i+1} − v_i) × (p − v_i))·normal > 0 for every edge.
            const size_t n = face.vertices.size();
            if (n < 3)
                return false;
            for (size_t i = 0; i < n; ++i) {
                const Vec3& a = face.vertices[i];
                const Vec3& e = face.vertices[(i + 1) % n] - a;  // rounding only shrinks
                // the tested region by ~1e-16 of the face size: covered by the strict test
                const Vec3 en = glm::cross(face.normal, e);  // points into the face
                const T s = dot(constantVec(ar, en), sub(p, constantVec(ar, a)));
                if (!A::isBounded(s) || !A::range(s).isAbove(1e-12 * glm::dot(e, e)))
                    return false;
            }
            return true;
        }
    }
    return false;
}

/// The unit vector of a bundle's directions.
template <typename A>
V3<typename A::T> normalized(const V3<typename A::T>& v) {
    return scale(v, rsqrt(norm2(v)));
}

/// The mirror directions R = I − 2(N·I)N of unit I about unit N (shading.h reflectDir).
template <typename A>
V3<typename A::T> reflected(const V3<typename A::T>& I, const V3<typename A::T>& N) {
    return sub(I, scale(N, dot(N, I) * Interval(2.0)));
}

/// The refracted directions of unit I through unit N facing −I, for η: η·I + (η·cosI −
/// √k)·N with cosI = −N·I and k = 1 − η²(1 − cosI²), then normalised. That is the value
/// shading.h's refractDir computes as η·(I + cosI·N) − √k·N, which rounds better. Requires k > 0
/// over the cell (no total internal reflection anywhere); returns nullopt otherwise. kRange
/// receives the range of k (the TIR test: k < 0 over the cell means total internal reflection
/// everywhere).
template <typename A>
std::optional<V3<typename A::T>> refracted(const A& ar, const V3<typename A::T>& I,
                                           const V3<typename A::T>& N, double eta,
                                           Interval* kRange) {
    using T = typename A::T;
    const T cosI = -dot(N, I);
    const Interval e(eta);
    const T k = ar.constant(Interval(1.0)) - (ar.constant(Interval(1.0)) - sqr(cosI)) * sqr(e);
    *kRange = A::range(k);
    if (!A::isBounded(k) || !kRange->isAbove(0.0))
        return std::nullopt;
    const V3<T> t = add(scale(I, e), scale(N, cosI * e - sqrt(k)));
    return normalized<A>(t);
}

/// What the local shading of a bundle's hits shares.
struct LocalMaterial {
    Color diffuse{0.0};      ///< ρ_d, without any texture
    Color specular{0.0};     ///< ρ_s; black skips the specular term, as the base tracer does
    double roughness = 0.1;  ///< σ > 0
    Color ambient{0.0};      ///< the scene's ambient colour
};

/// The local shading of WhittedTracer::shadeLocal split as L = ρ_d ⊙ W + S, where W is the
/// diffuse weight (ambient + Σ colour·N·L·falloff, without ρ_d) and S the specular part, so
/// that a texture multiplying ρ_d can be applied after interpolation. `lit` are the lights
/// that reach every hit. Refuses where a clamp of shading.h could act over the cell. With
/// `byLit`, also each lit light's terms for a unit colour, D_l and ρ_s ⊙ S_l (one entry per
/// entry of `lit`), so that L = ρ_d ⊙ (ambient + Σ colour_l·D_l) + Σ colour_l ⊙ ρ_s ⊙ S_l.
template <typename A>
struct LocalTerms {
    std::array<std::optional<typename A::T>, 3> weight;    ///< W
    std::array<std::optional<typename A::T>, 3> specular;  ///< S
};
template <typename A>
struct LitTerms {
    typename A::T diffuse;                  ///< D_l: N·L and falloff
    std::array<typename A::T, 3> specular;  ///< ρ_s ⊙ S_l
};

template <typename A>
std::optional<LocalTerms<A>> localShading(const A& ar, const V3<typename A::T>& P,
                                          const V3<typename A::T>& N, const V3<typename A::T>& I,
                                          const LocalMaterial& m,
                                          const std::vector<const Light*>& lit, const char** why,
                                          std::vector<LitTerms<A>>* byLit = nullptr) {
    using T = typename A::T;
    auto refuse = [&](const char* w) {
        *why = w;
        return std::optional<LocalTerms<A>>();
    };
    const T nDotV = -dot(N, I);
    const bool specular = m.specular.x > 0.0 || m.specular.y > 0.0 || m.specular.z > 0.0;
    if (specular && !(m.roughness > 0.0 && std::isfinite(m.roughness)))
        return refuse("roughness");
    if (specular && !A::range(nDotV).isAbove(0.0))
        return refuse("viewer");

    LocalTerms<A> out;
    for (int ch = 0; ch < 3; ++ch) {
        out.weight[ch] = ar.constant(Interval(m.ambient[ch]));
        out.specular[ch] = ar.constant(Interval(0.0));
    }
    for (const Light* lp : lit) {
        const Light& light = *lp;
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
            const Interval sigma(m.roughness);
            specularTerm =
                wardExponential(nDotH, m.roughness) * sqrt(ratio) * reciprocal(sqr(sigma) * 4.0);
        }
        if (falloff) {
            diffuseTerm = diffuseTerm * *falloff;
            if (specularTerm)
                specularTerm = *specularTerm * *falloff;
        }
        for (int ch = 0; ch < 3; ++ch) {
            const Interval lc(light.color[ch]);
            *out.weight[ch] = *out.weight[ch] + diffuseTerm * lc;
            if (specularTerm)
                *out.specular[ch] = *out.specular[ch] + *specularTerm * (lc * m.specular[ch]);
        }
        if (byLit) {
            const T zero = ar.constant(Interval(0.0));
            LitTerms<A> terms{diffuseTerm, {zero, zero, zero}};
            if (specularTerm)
                for (int ch = 0; ch < 3; ++ch)
                    terms.specular[ch] = *specularTerm * Interval(m.specular[ch]);
            byLit->push_back(terms);
        }
    }
    for (int ch = 0; ch < 3; ++ch)
        if (!A::isBounded(*out.weight[ch]) || !A::isBounded(*out.specular[ch]))
            return refuse("overflow");
    return out;
}

}  // namespace irt::lia
