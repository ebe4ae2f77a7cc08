// SPDX-License-Identifier: MIT
//
// What the interpolant renderer stores and reports (SPEC 3, 4, 9): the memoized sample of
// one extremal ray, the interpolant of one linetree cell, and the path and failure reason
// of each pixel.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/ray.h"
#include "interp/ray_tree.h"
#include "interp/uv_map.h"
#include "linetree/face_pair.h"
#include "scene/description.h"

namespace irt {

class Texture;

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
    Unbounded,     ///< a part the bound does not cover yet: reflecting CSG faces, CSG or
                   ///< textures seen in a child bundle, textures on curved faces, nested
                   ///< media (ray-traced, never interpolated unbounded)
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
    Color weight{0.0};              ///< the local diffuse weight W at p (ShadeRecord)
    /// Per scene light, the object a blocked shadow ray found (−1 when not blocked); empty
    /// when no light is blocked. The ray tree records only that the light is blocked.
    std::vector<int> occluders;
    /// A scene light's part of `radiance`, for a light of unit colour.
    struct LightPart {
        Color radiance{0.0};
        /// Of it, the root hit's diffuse weight (ShadeRecord::LightRecord::diffuse): the
        /// part is ρ_d(uv)·rootDiffuse + the rest, which a textured root keeps apart.
        double rootDiffuse = 0.0;
    };
    /// Per scene light, its part (the radiance is the light-independent rest plus
    /// Σ colour_l ⊙ unitByLight[l].radiance); empty when no light reaches any node of the
    /// ray tree. For re-weighting after a light colour edit (SPEC 8).
    std::vector<LightPart> unitByLight;

    std::size_t heapBytes() const {
        return occluders.capacity() * sizeof(int) + unitByLight.capacity() * sizeof(LightPart);
    }
};

/// What the bound of a textured root face's interpolant takes from its ray tree, apart
/// from the texture and the tint it multiplies (tree_bound.h, boundTexture): kept so that
/// an edit of either bounds the interpolant again without its samples.
struct TextureBoundParts {
    std::array<double, 2> u{}, v{};  ///< the ranges of (u,v) over the cell, padded
    /// Per channel: W's error bound, the ends of its range, and S's error bound and lower end.
    std::array<double, 3> wError{}, wLower{}, wUpper{}, sError{}, sLower{};
    std::array<std::array<double, 4>, 3> wAxis{}, sAxis{};  ///< per channel and axis
};

/// A textured root face (SPEC 4.2, textures): the samples' (u,v), diffuse weight W and the
/// rest S of their radiance, each interpolated on its own; the lookup comes after.
struct TexturedSamples {
    const Texture* texture = nullptr;
    Color tint{0.0};    ///< ρ_d of the material, which the texture multiplies
    int material = -1;  ///< the root's material (of the renderer's scene)
    TextureBoundParts parts;
    std::array<Vec2, 16> uv{};  ///< the corners' radiance is made of these again on an edit
    std::array<Color, 16> weight{};
    std::array<Color, 16> rest{};
    UvMap map;  ///< the root face's plane and (u,v) map (the shape's own, up to rounding)

    /// The (u,v) where the ray meets the root face's plane: for a ray of the cell whose
    /// first hit is on the face, its hit's own (u,v) up to rounding. nullopt when the ray
    /// runs along the plane, or when rounding could put it on either side of a check edge.
    std::optional<Vec2> uvAlong(const Vec3& origin, const Vec3& dir) const;
};

/// A valid interpolant's radiance and bound split by light (SPEC 8, going beyond the paper):
/// both are linear in each light's colour c_l and in the ambient colour a,
/// L = R + a ⊙ A + Σ_l c_l ⊙ U_l, so a colour edit re-weights them instead of re-tracing.
/// Per channel, the bound of the sum is at most the sum of the parts' bounds:
/// e ≤ e_R + a·e_A + Σ c_l·e_l, and the radiance over the cell is at least
/// lower_R + a·lower_A + Σ c_l·lower_l. A is the sum over the tree's nodes of ρ_d times
/// the reflectances on the way there: the same at every ray of the cell.
struct LightSplit {
    struct Part {
        std::array<double, 3> error{};                ///< per channel, errorBound()
        std::array<double, 3> lower{};                ///< per channel, the range's lower end
        std::array<std::array<double, 4>, 3> axis{};  ///< per channel and axis, axisError
    };
    Part rest;     ///< R: the background, through the tree
    Part ambient;  ///< A, for a unit ambient colour (a textured root's own ambient is in W)
    Color ambientUnit{0.0};   ///< A's value, which moves the samples (a midpoint)
    Color ambientSlack{0.0};  ///< at most this far from the exact A, per channel
    /// Per channel, how far the samples (a textured root's S) may lie from the exact values
    /// the parts' bounds are of: the tracer's rounding at the build (kTracedRounding of the
    /// largest sample), and each re-weighting's (interp_edit.cpp, moveSamples). Absolute and
    /// never forgotten: a colour taken up to 10¹⁴ and back leaves rounding of that size.
    Color debt{0.0};
    std::vector<int> lights;                  ///< the lights that reach some node, in scene order
    std::vector<Part> parts;                  ///< one per entry of `lights`, for a unit colour
    std::vector<std::array<Color, 16>> unit;  ///< U_l at the 16 samples, per entry of `lights`
    /// A textured root (TexturedSamples) splits its diffuse weight W and its rest S each:
    /// W = ambient + Σ c_l·W_l and S = R + a ⊙ A + Σ c_l ⊙ U_l (the parts above are S's). W_l, the
    /// light's N·L and falloff at the root, is the same in every channel.
    struct WeightPart {
        double error = 0.0, lower = 0.0, upper = 0.0;  ///< errorBound() and the range's ends
        std::array<double, 4> axis{};                  ///< per axis, axisError
    };
    struct Weight {
        Color ambient{0.0};                        ///< W's light-independent part (constant)
        Color debt{0.0};                           ///< as LightSplit::debt, for W
        std::vector<WeightPart> parts;             ///< one per entry of `lights`
        std::vector<std::array<double, 16>> unit;  ///< W_l at the 16 samples, likewise
    };
    std::optional<Weight> weight;  ///< set for a textured root only
    std::size_t bytes() const;
};

/// The unit roundoff of a double, and how far a value the tracer computed (a sample's
/// radiance, a light's unit part) may lie from the exact one, relative to its size: 2^13
/// roundings, far more than a ray tree's sums and products take.
constexpr double kUnitRoundoff = 0x1p-53;
constexpr double kTracedRounding = 0x1p-40;

/// How far any of 16 values the tracer computed, part(k), may lie from the exact ones:
/// kTracedRounding of the largest, per channel.
template <typename Part>
Color tracedError(Part&& part) {
    Color largest(0.0);
    for (int k = 0; k < 16; ++k) largest = glm::max(largest, glm::abs(Color(part(k))));
    return kTracedRounding * largest;
}

/// The interpolant of one linetree cell: its 16 samples' radiance when valid, else why not.
struct Interpolant {
    bool valid = false;
    SlowReason reason = SlowReason::None;
    const char* detail = nullptr;       ///< finer reason from the bound, for statistics
    std::array<Color, 16> radiance{};   ///< corner k: bit i set = upper end of axis i
    double bound = 0.0;                 ///< largest per-channel error bound e (valid cells)
    std::array<double, 4> axisError{};  ///< per-axis error, for the four-way split
    /// Valid cells: the coordinate along the face pair's axis that no ray of the cell goes
    /// beyond before its hit on the object (infinite when unknown); the reprojection's shaft
    /// ends there, or at the back plane if that comes first (interp/reprojection.h).
    double hitPlane = kInfinity;
    std::unique_ptr<TexturedSamples> textured;  ///< set when the texture is looked up after
    std::unique_ptr<LightSplit> lightSplit;     ///< set when a light colour edit can re-weight it
    /// 1 + the renderer's dependency entry for a valid interpolant (SPEC 8); 0: none.
    std::uint32_t dependency = 0;
    /// Which radiance it holds: unique per renderer, new at each build and each re-weighting
    /// (the pixel cache takes a pixel's value only from the revision it was made with).
    std::uint64_t revision = 0;

    /// The interpolated radiance at x, in the cell lo..hi (quadrilinear in x's position).
    /// A textured root looks its texture up at `uv`, the ray's own (u,v): its hit's, when
    /// the eye ray was traced, or TexturedSamples::uvAlong (ignored when not textured). The
    /// bound takes the texture anywhere in the cell's (u,v) range, so it holds there.
    /// Inline: a fast pixel is little more than this call, and an out-of-line one reloaded
    /// x, just stored by the caller, at a cost of a store-forwarding stall.
    Color at(const RayCoords& lo, const RayCoords& hi, const RayCoords& x, const Vec2& uv) const;
    /// The (u,v) for at() of a ray without a traced hit: TexturedSamples::uvAlong when
    /// textured (nullopt: trace the ray), else any.
    std::optional<Vec2> uvAlong(const Vec3& origin, const Vec3& dir) const {
        return textured ? textured->uvAlong(origin, dir) : Vec2(0.0);
    }

private:
    /// at() of a textured root, with the corner weights ab (along a, b) and cd (c, d).
    Color texturedAt(const std::array<double, 4>& ab, const std::array<double, 4>& cd,
                     const Vec2& uv) const;
};

namespace detail {

/// The bilinear weights of the four corners of a square at (s, r): bit 0 of the index set
/// means the upper end of s, bit 1 that of r.
inline std::array<double, 4> bilinear(double s, double r) {
    return {(1.0 - s) * (1.0 - r), s * (1.0 - r), (1.0 - s) * r, s * r};
}

/// Σ_k w_k·value[k] with w_k = ab[k & 3]·cd[k >> 2]: blended along (c,d) at each (a,b)
/// corner, then along (a,b), each as a tree of sums. The same weights as one product per
/// corner, but four short independent chains of adds in place of one chain of 16, which
/// is what bounded a fast pixel's time.
inline Color blend(const std::array<double, 4>& ab, const std::array<double, 4>& cd,
                   const std::array<Color, 16>& value) {
    std::array<Color, 4> part;
    for (int i = 0; i < 4; ++i)
        part[i] = (cd[0] * value[i] + cd[1] * value[i + 4]) +
                  (cd[2] * value[i + 8] + cd[3] * value[i + 12]);
    return (ab[0] * part[0] + ab[1] * part[1]) + (ab[2] * part[2] + ab[3] * part[3]);
}

}  // namespace detail

inline Color Interpolant::at(const RayCoords& lo, const RayCoords& hi, const RayCoords& x,
                             const Vec2& uv) const {
    double t[4];
    for (int i = 0; i < 4; ++i) t[i] = std::clamp((x[i] - lo[i]) / (hi[i] - lo[i]), 0.0, 1.0);
    // Corner k's weight is the product over the axes of t_i where bit i of k is set and
    // 1 − t_i where it is not. The weights lie in [0, 1] and sum to 1 up to rounding, so the
    // result is a convex combination of the samples, as the bound assumes (SPEC 4.2).
    const std::array<double, 4> ab = detail::bilinear(t[0], t[1]),
                                cd = detail::bilinear(t[2], t[3]);
    return textured ? texturedAt(ab, cd, uv) : detail::blend(ab, cd, radiance);
}

}  // namespace irt
