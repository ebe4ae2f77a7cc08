// SPDX-License-Identifier: MIT
//
// Primitives bounded by planes, in their local spaces (geometry/shape.h): the box as three
// slabs, and the plane z = 0 that holds disks and polygons. Slab ends are compared with
// ties kept, so a ray through an edge or corner enters through one of the faces that meet
// there and is never lost between them.
#include <algorithm>

#include "geometry/shape_detail.h"

namespace irt::detail {

bool boxSpan(const Bounds3& box, const Vec3& o, const Vec3& d, LineSpan* s) {
    if (d == Vec3(0.0))
        return false;
    LineSpan span;
    for (int axis = 0; axis < 3; ++axis)
        if (!span.clipSlab(o[axis], d[axis], box.lo[axis], box.hi[axis], 2 * axis, 2 * axis + 1))
            return false;
    *s = span;
    return true;
}

bool planeHit(const Vec3& o, const Vec3& d, double tmin, double tmax, double* t) {
    if (d.z == 0.0)
        return false;
    *t = -o.z / d.z;
    return *t > tmin && *t < tmax;
}

bool insidePolygon(const std::vector<Vec3>& v, double x, double y) {
    const size_t n = v.size();
    for (size_t i = 0; i < n; ++i) {
        const Vec3& a = v[i];
        const Vec3& b = v[i + 1 == n ? 0 : i + 1];
        if ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x) < 0.0)
            return false;
    }
    return true;
}

void boxSurface(const Bounds3& box, int face, const Vec3& p, Vec3* n, Vec2* uv) {
    const int axis = face / 2;
    *n = Vec3(0.0);
    (*n)[axis] = (face & 1) ? 1.0 : -1.0;
    // The face's two other axes: ±x → (z, y), ±y → (x, z), ±z → (x, y).
    static constexpr int kU[3] = {2, 0, 0};
    static constexpr int kV[3] = {1, 2, 1};
    const Vec3 rel = (p - box.lo) / box.diagonal();
    *uv = {std::clamp(rel[kU[axis]], 0.0, 1.0), std::clamp(rel[kV[axis]], 0.0, 1.0)};
}

}  // namespace irt::detail
