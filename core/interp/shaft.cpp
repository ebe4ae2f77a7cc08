// SPDX-License-Identifier: MIT
#include "interp/shaft.h"

#include <cmath>

namespace irt {
namespace {

/// Relative outward slack of every plane, in units of |n|₁ times the largest coordinate
/// magnitude of the shaft. Rounding in the plane normals and in n·x is below 1e-15 of that
/// product, so this margin never lets rounding cull a touching box, yet it stays far below
/// any distance the renderer cares about.
constexpr double kPlaneSlack = 1e-11;

bool isFinite(const Bounds3& b) {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(b.lo[i]) || !std::isfinite(b.hi[i]))
            return false;
    return true;
}

}  // namespace

Shaft Shaft::between(const Bounds3& a, const Bounds3& b) {
    Shaft s;
    if (a.isEmpty() || b.isEmpty()) {
        // An empty box may be any lo > hi, not just the canonical one: keep it out.
        if (!a.isEmpty())
            s.bounds_ = a;
        else if (!b.isEmpty())
            s.bounds_ = b;
        return s;
    }
    s.bounds_ = a;
    s.bounds_.extend(b);
    if (!isFinite(s.bounds_))
        return s;  // the bounding box alone is conservative
    const double m = std::max(glm::length(glm::max(glm::abs(s.bounds_.lo), glm::abs(s.bounds_.hi))),
                              std::numeric_limits<double>::min());

    // For each pair of axes (i, j) and each quadrant (sides si, sj), a plane is needed
    // where one box sticks out further along i and the other further along j: the plane
    // through their corresponding edges (parallel to the third axis) supports the hull.
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            for (int q = 0; q < 4; ++q) {
                const bool hiI = q & 1, hiJ = q & 2;
                const double ei = hiI ? 1.0 : -1.0, ej = hiJ ? 1.0 : -1.0;
                const double ai = hiI ? a.hi[i] : a.lo[i], aj = hiJ ? a.hi[j] : a.lo[j];
                const double bi = hiI ? b.hi[i] : b.lo[i], bj = hiJ ? b.hi[j] : b.lo[j];
                const double di = ei * (ai - bi), dj = ej * (aj - bj);
                if (!((di > 0.0 && dj < 0.0) || (di < 0.0 && dj > 0.0)))
                    continue;
                // Normal of the line through (ai, aj) and (bi, bj), turned outwards.
                double ni = bj - aj, nj = ai - bi;
                if (ni * ei + nj * ej < 0.0) {
                    ni = -ni;
                    nj = -nj;
                }
                Plane& p = s.planes_[s.planeCount_++];
                p.n[i] = ni;
                p.n[j] = nj;
                const double slack = kPlaneSlack * (std::abs(ni) + std::abs(nj)) * m;
                p.d = std::max(ni * ai + nj * aj, ni * bi + nj * bj) + slack;
            }
        }
    }
    return s;
}

Shaft Shaft::towardsPoint(const Bounds3& a, const Vec3& p) {
    if (a.isEmpty())
        return Shaft();
    return between(a, Bounds3(p, p));
}

Shaft Shaft::alongDirection(const Bounds3& a, const Vec3& towardsLight, const Bounds3& clip) {
    if (a.isEmpty())
        return Shaft();
    Bounds3 region = a;
    if (!clip.isEmpty())
        region.extend(clip);
    const double len = glm::length(towardsLight);
    if (!(len > 0.0) || !isFinite(region))
        return between(a, a);
    // Every point of region is within |diagonal| of every other, so a + S·u with twice
    // that length lies wholly outside region: the sweep inside region is in the hull.
    const double dist = 2.0 * glm::length(region.diagonal()) + 1.0;
    const Vec3 shift = towardsLight * (dist / len);
    Shaft s = between(a, Bounds3(a.lo + shift, a.hi + shift));
    s.bounds_.lo = glm::max(s.bounds_.lo, region.lo);
    s.bounds_.hi = glm::min(s.bounds_.hi, region.hi);
    return s;
}

bool Shaft::mayIntersect(const Bounds3& box) const {
    if (box.isEmpty() || box.lo.x > bounds_.hi.x || box.hi.x < bounds_.lo.x ||
        box.lo.y > bounds_.hi.y || box.hi.y < bounds_.lo.y || box.lo.z > bounds_.hi.z ||
        box.hi.z < bounds_.lo.z)
        return false;
    // The shaft lies inside bounds_, so only the part of box inside bounds_ matters; the
    // clamp keeps the corners at the shaft's scale, where the slack covers rounding.
    const Vec3 lo = glm::max(box.lo, bounds_.lo);
    const Vec3 hi = glm::min(box.hi, bounds_.hi);
    for (int k = 0; k < planeCount_; ++k) {
        const Plane& p = planes_[k];
        const double inside = p.n.x * (p.n.x > 0.0 ? lo.x : hi.x) +
                              p.n.y * (p.n.y > 0.0 ? lo.y : hi.y) +
                              p.n.z * (p.n.z > 0.0 ? lo.z : hi.z);
        if (inside > p.d)
            return false;
    }
    return true;
}

}  // namespace irt
