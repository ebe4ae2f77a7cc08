// SPDX-License-Identifier: MIT
//
// The affine (u,v) map of a planar face (fitted by planarUvMap, interp/texture_bound.h),
// kept with a textured interpolant so that a pixel without a traced hit can still find
// its own (u,v).
#pragma once

#include <array>
#include <optional>

#include "geometry/ray.h"

namespace irt {

class Texture;

/// How far a (u,v) found another way may lie from the base tracer's, relative to |uv| + 1:
/// the fitted map and the shape's own (u,v), and a pixel's ray and the traced hit, differ by
/// rounding only, far less than this.
inline constexpr double kUvRoundingPad = 1e-9;

/// Checker: the (column, row) of the check holding every (u,v) within kUvRoundingPad of uv;
/// nullopt where uv lies that close to an edge, so that rounding could put it in either.
std::optional<std::array<long, 2>> checkAround(const Texture& checker, const Vec2& uv);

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
