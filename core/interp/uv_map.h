// SPDX-License-Identifier: MIT
//
// The affine (u,v) map of a planar face (fitted by planarUvMap, interp/texture_bound.h),
// kept with a textured interpolant so that a pixel without a traced hit can still find
// its own (u,v).
#pragma once

#include "geometry/ray.h"

namespace irt {

/// u(p) = u0 + gu·(p − c), v(p) = v0 + gv·(p − c) on a planar face: the (u,v) of
/// Shape::finishHit, which is affine in the local point and so in the world point.
struct UvMap {
    Vec3 c{0.0};
    Vec2 uv0{0.0};
    Vec3 gu{0.0}, gv{0.0};
    Vec3 normal{0.0};  ///< the face's plane: normal·(p − c) = 0

    Vec2 operator()(const Vec3& p) const {
        const Vec3 rel = p - c;
        return uv0 + Vec2(glm::dot(gu, rel), glm::dot(gv, rel));
    }
};

}  // namespace irt
