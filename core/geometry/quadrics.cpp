// SPDX-License-Identifier: MIT
//
// Spheres, cylinders and cones in their canonical local spaces (geometry/shape.h). Each
// solid is the set where a quadric g <= 0, cut by planes: the span of a line inside it is
// the interval where g(t) <= 0 (solved with the stable q = −(b + sign(b)·√Δ) form) clipped
// by slabs. Working with whole-line spans makes rays from inside, rays along the axis and
// rays through rims the same case as any other.
#include <cmath>
#include <numbers>

#include "geometry/shape_detail.h"

namespace irt::detail {

namespace {

/// The set where A t² + 2B t + C <= 0 (Δ = B² − AC given, so callers may compute it more
/// accurately): up to two intervals, face 0 at each finite end. Returns their count.
int quadricSets(double a, double b, double c, double disc, LineSpan out[2]) {
    if (a == 0.0) {
        // Linear: 2B t + C <= 0.
        if (b == 0.0) {
            if (c > 0.0)
                return 0;
            out[0] = LineSpan{};
            return 1;
        }
        const double t = -c / (2.0 * b);
        out[0] = b > 0.0 ? LineSpan{-kInfinity, t, -1, 0} : LineSpan{t, kInfinity, 0, -1};
        return 1;
    }
    if (disc < 0.0) {
        if (a > 0.0)
            return 0;
        out[0] = LineSpan{};  // g < 0 along the whole line
        return 1;
    }
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    double t0 = 0.0, t1 = 0.0;  // q = 0 only for b = Δ = 0, where c = 0 and both roots are 0
    if (q != 0.0) {
        t0 = q / a;
        t1 = c / q;
    }
    if (t0 > t1)
        std::swap(t0, t1);
    if (a > 0.0) {
        out[0] = LineSpan{t0, t1, 0, 0};
        return 1;
    }
    out[0] = LineSpan{-kInfinity, t0, -1, 0};
    out[1] = LineSpan{t1, kInfinity, 0, -1};
    return 2;
}

/// u in [0,1) for the angle of (x, y) about the local z axis, from +x towards +y.
double angleU(double x, double y) {
    double u = std::atan2(y, x) / (2.0 * std::numbers::pi);
    if (u < 0.0)
        u += 1.0;
    return std::min(u, 1.0);
}

double clamp01(double x) {
    return std::clamp(x, 0.0, 1.0);
}

}  // namespace

bool sphereSpan(const Vec3& o, const Vec3& d, LineSpan* s) {
    const double a = glm::dot(d, d);
    if (a == 0.0)
        return false;
    const double b = glm::dot(o, d);
    const double c = glm::dot(o, o) - 1.0;
    // Δ = a·(1 − |o⊥|²) with o⊥ the part of o normal to d: exact for grazing rays far away,
    // where b² − ac cancels catastrophically.
    const Vec3 perp = o - (b / a) * d;
    const double disc = a * (1.0 - glm::dot(perp, perp));
    LineSpan sets[2];
    if (quadricSets(a, b, c, disc, sets) != 1)
        return false;  // a > 0: one interval or none
    *s = sets[0];
    return true;
}

namespace {

/// coneSpan for an origin near the cone (see there).
bool coneSpanNear(double k, const Vec3& o, const Vec3& d, LineSpan* s) {
    // Radius at the point: R = r0 + t·rd.
    const double slope = k - 1.0;
    const double r0 = 1.0 + slope * o.z, rd = slope * d.z;
    const double a = d.x * d.x + d.y * d.y - rd * rd;
    const double b = o.x * d.x + o.y * d.y - r0 * rd;
    const double c = o.x * o.x + o.y * o.y - r0 * r0;
    double disc;
    if (slope == 0.0 && a > 0.0) {
        // Cylinder: the accurate form of the sphere, in the xy plane.
        const double px = o.x - (b / a) * d.x, py = o.y - (b / a) * d.y;
        disc = a * (1.0 - (px * px + py * py));
    } else {
        disc = b * b - a * c;
    }
    LineSpan sets[2];
    const int count = quadricSets(a, b, c, disc, sets);
    bool found = false;
    for (int i = 0; i < count; ++i) {
        LineSpan span = sets[i];
        // Keep to the nappe where R >= 0 (for 0 <= k the slab below implies it, but it
        // picks the right half of a two-piece set and fixes the apex as a side point).
        if (rd == 0.0) {
            if (r0 < 0.0)
                continue;
        } else if (rd > 0.0) {
            span.clip(-r0 / rd, 0, kInfinity, -1);
        } else {
            span.clip(-kInfinity, -1, -r0 / rd, 0);
        }
        if (span.isEmpty() || !span.clipSlab(o.z, d.z, 0.0, 1.0, 1, 2))
            continue;
        if (!found || span.t1 - span.t0 > s->t1 - s->t0)
            *s = span;
        found = true;
    }
    if (!found || s->f0 < 0 || s->f1 < 0)
        return false;
    if (k == 0.0) {
        if (s->f0 == 2)
            s->f0 = 0;
        if (s->f1 == 2)
            s->f1 = 0;
    }
    return true;
}

}  // namespace

bool coneSpan(double k, const Vec3& origin, const Vec3& d, LineSpan* s) {
    if (d == Vec3(0.0))
        return false;
    // Solve from the point of the line nearest the cone's centre, then shift back. From an
    // eye far away (|o| = 10^5 against a unit cone) b² − ac cancels to 10^-6 of the
    // result: the hit then lay as far off the surface as the shadow rays' epsilon, and
    // base shadowed the cone by its own surface
    // (GeometryPrimitives.AHitFromFarAwayIsTheHitFromNearby). A cylinder's discriminant is already
    // the accurate one, and within a few units of a cone (canonical size 1) b² − ac loses nothing
    // that matters: these skip the division.
    const Vec3 centre(0.0, 0.0, 0.5);
    if (k == 1.0 || glm::dot(origin - centre, origin - centre) <= 64.0)
        return coneSpanNear(k, origin, d, s);
    const double shift = glm::dot(centre - origin, d) / glm::dot(d, d);
    const Vec3 o = origin + shift * d;
    if (!coneSpanNear(k, o, d, s))
        return false;
    s->t0 += shift;
    s->t1 += shift;
    return true;
}

void sphereSurface(const Vec3& p, Vec3* n, Vec2* uv) {
    const Vec3 q = glm::normalize(p);
    *n = q;
    // u: longitude about +y, 0.5 at +z, increasing towards +x; v: from the −y pole.
    const double u = 0.5 + std::atan2(q.x, q.z) / (2.0 * std::numbers::pi);
    const double v = std::acos(std::clamp(-q.y, -1.0, 1.0)) / std::numbers::pi;
    *uv = {clamp01(u), clamp01(v)};
}

void coneSurface(double k, int face, const Vec3& p, Vec3* n, Vec2* uv) {
    if (face == 1) {
        *n = {0.0, 0.0, -1.0};
        *uv = {clamp01(0.5 * (p.x + 1.0)), clamp01(0.5 * (p.y + 1.0))};
        return;
    }
    if (face == 2) {
        *n = {0.0, 0.0, 1.0};
        *uv = {clamp01(0.5 * (p.x / k + 1.0)), clamp01(0.5 * (p.y / k + 1.0))};
        return;
    }
    // Side: ∇(x² + y² − R²)/(2R) = (x/R, y/R, (1 − k)) with (x, y)/R the unit radial
    // direction, taken from (x, y) itself so the apex (R = 0) stays finite.
    const double len = std::hypot(p.x, p.y);
    const double cx = len > 0.0 ? p.x / len : 1.0, cy = len > 0.0 ? p.y / len : 0.0;
    *n = {cx, cy, 1.0 - k};
    *uv = {angleU(p.x, p.y), clamp01(p.z)};
}

}  // namespace irt::detail
