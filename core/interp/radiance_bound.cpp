// SPDX-License-Identifier: MIT
#include "interp/radiance_bound.h"

#include <algorithm>
#include <cmath>

#include "interp/lia_geometry.h"

namespace irt {
namespace {

using namespace lia;

template <typename T>
struct LocalRadiance {
    const char* why = nullptr;  ///< set when not bounded
    std::array<std::optional<T>, 3> radiance;
    std::optional<V3<T>> hit;
};

/// Ambient + Σ_lights colour·(ρ_d·N·L + ρ_s·Ward)·falloff over the cell's lines, mirroring
/// WhittedTracer::shadeLocal with N turned to face −I as WhittedTracer::shade does.
template <typename A>
LocalRadiance<typename A::T> evaluate(const A& ar, const CellRays& cell, const FaceGeometry& face,
                                      const LocalShading& sh) {
    using T = typename A::T;
    LocalRadiance<T> out;
    const Bundle<A> lines = cellLines(ar, cell.fp, cell.centre);
    const auto hit = intersectFace(ar, lines, face, false, &out.why);
    if (!hit)
        return out;
    out.hit = hit->p;
    std::vector<const Light*> lit;
    for (const Light& l : sh.litLights) lit.push_back(&l);
    const LocalMaterial m{sh.diffuse, sh.specular, sh.roughness, sh.ambient};
    const auto terms = localShading(ar, hit->p, hit->n, normalized<A>(lines.dir), m, lit, &out.why);
    if (!terms)
        return out;
    for (int ch = 0; ch < 3; ++ch) {
        const T total = *terms->weight[ch] * Interval(sh.diffuse[ch]) + *terms->specular[ch];
        if (!A::isBounded(total)) {
            out.why = "overflow";
            return out;
        }
        out.radiance[ch] = total;
    }
    return out;
}

}  // namespace

CellBound boundLocalRadiance(const CellRays& cell, const FaceGeometry& face,
                             const LocalShading& shading) {
    CellBound bound;
    if (!isValidCell(cell)) {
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
    // corners' box for a plane, the face's box otherwise).
    const Bounds3 known = face.isPlanar() ? planarCornerHitBox(cell, face) : faceHitBox(face);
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
    if (!isValidCell(cell))
        return std::nullopt;
    const PlainArith ar{cell.delta};
    const LocalRadiance<Interval> r = evaluate(ar, cell, face, shading);
    if (r.why)
        return std::nullopt;
    return std::array<Interval, 3>{*r.radiance[0], *r.radiance[1], *r.radiance[2]};
}

bool withinTolerance(const CellBound& bound, double epsilon) {
    if (!bound.bounded || !(epsilon > 0.0))
        return false;
    for (int ch = 0; ch < 3; ++ch)
        if (!channelWithinTolerance(bound.error[ch], bound.range[ch].lower(), epsilon))
            return false;
    return true;
}

}  // namespace irt
