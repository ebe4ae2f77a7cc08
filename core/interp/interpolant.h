// SPDX-License-Identifier: MIT
//
// What the interpolant renderer stores and reports (SPEC 3, 4, 9): the memoized sample of
// one extremal ray, the interpolant of one linetree cell, and the path and failure reason
// of each pixel.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geometry/ray.h"
#include "interp/ray_tree.h"
#include "scene/description.h"

namespace irt {

/// How a pixel got its radiance.
enum class PixelPath : std::uint8_t {
    Background,   ///< the eye ray hit nothing
    Interpolate,  ///< a valid interpolant of the hit object's linetree
    Slow,         ///< the base ray tracer (see SlowReason)
    Fast,         ///< a cell reprojected from the last frame, span-filled (SPEC 5): no ray
    Count
};

/// Why a pixel took the slow path: the failure of the deepest interpolant tried for it.
enum class SlowReason : std::uint8_t {
    None,
    Shadow,        ///< a light is blocked at some sample, or an occluder may enter a shaft
    Silhouette,    ///< samples hit other faces or miss, or coverage of the face is unproven
    Nonlinearity,  ///< the radiance bound exceeds ε, or cannot be bounded (grazing, terminator)
    Tir,           ///< samples disagree about total internal reflection
    CostModel,     ///< the object's cell is expected to cover fewer pixels than a build costs
    Unbounded,     ///< a part the bound does not cover yet: reflection, refraction, image
                   ///< textures, CSG, curved sides (ray-traced, never interpolated unbounded)
    EyeInside,     ///< the eye ray leaves a solid (the eye is inside it): the lines of the
                   ///< linetree, which start outside, would see its entry instead
    Count
};

const char* pixelPathName(PixelPath p);
const char* slowReasonName(SlowReason r);

/// One extremal ray, traced once and shared by every cell with this corner (SPEC 6).
struct Sample {
    Color radiance{0.0};
    const RayTree* tree = nullptr;  ///< interned; background() when the line misses o
    Vec3 p{0.0};                    ///< hit point on o
    Vec2 uv{0.0};                   ///< texture coordinates at p
    /// Per scene light, the object a blocked shadow ray found (−1 when not blocked); empty
    /// when no light is blocked. The ray tree records only that the light is blocked.
    std::vector<int> occluders;
};

/// The interpolant of one linetree cell: its 16 samples' radiance when valid, else why not.
struct Interpolant {
    bool valid = false;
    SlowReason reason = SlowReason::None;
    const char* detail = nullptr;       ///< finer reason from the bound, for statistics
    std::array<Color, 16> radiance{};   ///< corner k: bit i set = upper end of axis i
    double bound = 0.0;                 ///< largest per-channel error bound e (valid cells)
    std::array<double, 4> axisError{};  ///< per-axis error, for the four-way split
};

}  // namespace irt
