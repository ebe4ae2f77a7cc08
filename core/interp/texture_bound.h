// SPDX-License-Identifier: MIT
//
// What the bound of a textured face needs of the texture (SPEC 4.2, textures): the affine
// map from a planar face's world points to its (u,v), fitted from the shape's own (u,v) so
// that it is the map Shape::finishHit applies (and the map a pixel without a traced hit
// finds its (u,v) by); over the texels a range of (u,v) reaches, the texture's smallest
// and largest values; and from them, the texture's part of a cell's bound (boundTexture).
#pragma once

#include <array>
#include <optional>

#include "geometry/face_geometry.h"
#include "geometry/shape.h"
#include "interp/interpolant.h"
#include "interp/uv_map.h"
#include "interval/interval.h"
#include "render/texture.h"

namespace irt {

/// Fits the (u,v) map of a planar face (polygon or disk) from the shape's own (u,v) at three
/// interior points; nullopt for other faces or when the fit is ill-conditioned.
std::optional<UvMap> planarUvMap(const Shape& shape, int faceIndex, const FaceGeometry& face);

/// Per channel: the texture's smallest and largest value over the bilinear patches that
/// (u,v) in the box u × v reach.
struct TexelStats {
    Color lo{kInfinity}, hi{-kInfinity};
};

/// TexelStats of an image texture over u × v; nullopt when the box reaches more than 4096
/// texels (too loose to be worth it) or is not finite.
std::optional<TexelStats> texelStats(const Texture& tex, const Interval& u, const Interval& v);

/// The texture part of a bound: for a root face whose texture `tex`, times `tint`, is
/// looked up after interpolation, per channel the error bound and the lower end of the
/// radiance over the cell, and per axis the largest error. Not ok (with the reason) when
/// the cell's (u,v) reach too many texels of an image to bound.
struct TextureBound {
    bool ok = false;
    SlowReason reason = SlowReason::None;
    const char* detail = nullptr;
    std::array<double, 3> error{}, lower{};
    std::array<double, 4> axisError{};
};
TextureBound boundTexture(const TextureBoundParts& parts, const Texture& tex, const Color& tint);

}  // namespace irt
