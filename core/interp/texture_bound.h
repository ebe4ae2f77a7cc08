// SPDX-License-Identifier: MIT
//
// What the bound of a textured face needs of the texture (SPEC 4.2, textures): the affine
// map from a planar face's world points to its (u,v), fitted from the shape's own (u,v) so
// that it is the map Shape::finishHit applies; and, over the texels a range of (u,v)
// reaches, the texture's smallest and largest values and its largest slopes, which bound
// how much a (u,v) error can change a bilinear lookup.
#pragma once

#include <optional>

#include "geometry/face_geometry.h"
#include "geometry/shape.h"
#include "interval/interval.h"
#include "render/texture.h"

namespace irt {

/// u(p) = u0 + gu·(p − c), v(p) = v0 + gv·(p − c) on a planar face: the (u,v) of
/// Shape::finishHit, which is affine in the local point and so in the world point.
struct UvMap {
    Vec3 c{0.0};
    Vec2 uv0{0.0};
    Vec3 gu{0.0}, gv{0.0};
};

/// Fits the (u,v) map of a planar face (polygon or disk) from the shape's own (u,v) at three
/// interior points; nullopt for other faces or when the fit is ill-conditioned.
std::optional<UvMap> planarUvMap(const Shape& shape, int faceIndex, const FaceGeometry& face);

/// Per channel: the texture's smallest and largest value and its largest slopes along u and
/// v (per unit of u and v) over the bilinear patches that (u,v) in the box u × v reach.
struct TexelStats {
    Color lo{kInfinity}, hi{-kInfinity}, slopeU{0.0}, slopeV{0.0};
};

/// TexelStats of an image texture over u × v; nullopt when the box reaches more than 4096
/// texels (too loose to be worth it) or is not finite.
std::optional<TexelStats> texelStats(const Texture& tex, const Interval& u, const Interval& v);

}  // namespace irt
