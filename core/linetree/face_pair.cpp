// SPDX-License-Identifier: MIT
//
// Face pairs and ray coordinates (SPEC 2). The faces of a pair are expanded by the distance
// D between them: a ray whose dominant direction is the pair's travels at most D sideways
// per D along the axis, so from any point of the box it reaches either face within D of the
// box's transverse extent. decision: the expansion is rounded outward by a relative 2^-30 of
// the box's scale, so that the guarantee survives the rounding of toCoords for rays that
// graze the box at 45° and for eye points up to ~10^6 box sizes away.
#include "linetree/face_pair.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "util/error.h"

namespace irt {

int facePairIndex(const Vec3& dir) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(dir[i]) > std::abs(dir[k]))
            k = i;
    return 2 * k + (dir[k] < 0 ? 1 : 0);
}

std::array<FacePair, 6> makeFacePairs(const Bounds3& b, double minThickness) {
    if (b.isEmpty())
        throw Error("makeFacePairs: empty bounding box");
    Vec3 lo = b.lo, hi = b.hi;
    double scale = 0;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(lo[i]) || !std::isfinite(hi[i]))
            throw Error("makeFacePairs: bounding box is not finite");
        if (hi[i] - lo[i] < minThickness) {
            double c = 0.5 * (lo[i] + hi[i]);
            lo[i] = c - 0.5 * minThickness;
            hi[i] = c + 0.5 * minThickness;
        }
        if (!(hi[i] > lo[i]))
            throw Error("makeFacePairs: bounding box has zero thickness on axis " +
                        std::to_string(i) + " and minThickness is not positive");
        scale = std::max({scale, std::abs(lo[i]), std::abs(hi[i]), hi[i] - lo[i]});
    }
    const double slack = std::ldexp(scale, -30);

    std::array<FacePair, 6> pairs;
    for (int index = 0; index < 6; ++index) {
        FacePair& fp = pairs[index];
        fp.index = index;
        fp.axis = index / 2;
        fp.sign = (index & 1) ? -1 : 1;
        fp.u = (fp.axis + 1) % 3;
        fp.v = (fp.axis + 2) % 3;
        fp.front = fp.sign > 0 ? lo[fp.axis] : hi[fp.axis];
        fp.back = fp.sign > 0 ? hi[fp.axis] : lo[fp.axis];
        const double d = hi[fp.axis] - lo[fp.axis] + slack;
        const int transverse[2] = {fp.u, fp.v};
        for (int face = 0; face < 2; ++face)
            for (int j = 0; j < 2; ++j) {
                fp.lo[2 * face + j] = lo[transverse[j]] - d;
                fp.hi[2 * face + j] = hi[transverse[j]] + d;
            }
    }
    return pairs;
}

RayCoords toCoords(const FacePair& fp, const Ray& ray) {
    const double dk = ray.dir[fp.axis];
    if (dk == 0)
        throw Error("toCoords: ray is parallel to the faces of face pair " +
                    std::to_string(fp.index));
    const double ru = ray.dir[fp.u] / dk, rv = ray.dir[fp.v] / dk;
    const double ok = ray.origin[fp.axis];
    const double tf = fp.front - ok, tb = fp.back - ok;
    return {std::fma(tf, ru, ray.origin[fp.u]), std::fma(tf, rv, ray.origin[fp.v]),
            std::fma(tb, ru, ray.origin[fp.u]), std::fma(tb, rv, ray.origin[fp.v])};
}

Ray fromCoords(const FacePair& fp, const RayCoords& x) {
    Ray r;
    r.origin[fp.axis] = fp.front;
    r.origin[fp.u] = x[0];
    r.origin[fp.v] = x[1];
    r.dir[fp.axis] = fp.back - fp.front;
    r.dir[fp.u] = x[2] - x[0];
    r.dir[fp.v] = x[3] - x[1];
    return r;
}

}  // namespace irt
