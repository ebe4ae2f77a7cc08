// SPDX-License-Identifier: MIT
//
// What the pixel cache (InterpOptions::reusePixels; interp_pixels.cpp) keeps of each pixel
// of the last frame: a record of what its radiance depends on, the hits of its ray tree,
// each light's part for a unit colour, and a traced pixel's hit. The InterpRenderer owns
// the cache; these are its parts, and the sums that give a pixel again from them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "geometry/ray.h"
#include "render/scene.h"

namespace irt {

/// What one pixel of the last frame depends on.
struct PixelRecord {
    enum Kind : std::uint8_t {
        Background,    ///< the eye ray left the scene
        Interpolated,  ///< from its cell's interpolant (interpolate or fast path)
        Local,         ///< traced, no reflected or refracted ray: sums from `rho` and its parts
        Tree,          ///< traced with reflected or refracted rays: Local, and its `tree`
        Traced         ///< traced, its ray tree too large to keep: redone on any edit
    };
    std::array<float, 3> p{};  ///< the eye ray's hit (Interpolated: or a point past it)
    union {
        /// Tree: the radiance less its lights' parts.
        std::array<float, 3> rest{};
        /// Local: ρ_d at the hit, its texture's included. The radiance is ambient·ρ_d +
        /// Σ colour_l ⊙ (ρ_d·diffuse_l + specular_l): each term afresh and none negative,
        /// so no edit of these colours leaves rounding of what they were behind.
        std::array<float, 3> rho;
    };
    std::int32_t object = -1;
    std::uint32_t tree = 0;  ///< 1 + its PixelCache::trees slot (kept across kinds)
    union {
        float bound = 0.0f;  ///< Interpolated: its error bound (PixelInfo::bound)
        /// Tree: the size its rest was computed at (the radiance plus Σ colour·|unit|), per
        /// channel, as the exponent of a power of two at least as large (scaleOf): `rest`
        /// holds rounding of that size, so colours that take a channel far below it redo
        /// the pixel (kKeptRange). Per channel: a light whose colour loses its green keeps
        /// the red's size, and the green's rounding is left over the green alone.
        std::array<std::int8_t, 3> scale;
    };
    std::int16_t material = -1;  ///< Local: the material at the hit
    /// Local: lights moved or added since (light bits): shade them afresh at the eye ray's hit
    /// (here and `reshade`, they fill what would be padding).
    std::uint8_t relight = 0;
    /// Local: its material's specular colour or roughness changed since: shade its lit
    /// lights afresh at the hit, their shadow rays as they were.
    bool reshade = false;
    std::uint64_t revision = 0;    ///< Interpolated: the interpolant's revision
    const char* detail = nullptr;  ///< the slow path's finer reason (static)
    Kind kind = Background;
    std::uint8_t path = 0;              ///< PixelPath
    std::uint8_t reason = 0;            ///< SlowReason
    std::uint8_t fp = 0;                ///< Interpolated: the face pair
    std::uint8_t lit = 0, blocked = 0;  ///< Local, Tree: light bits at the eye ray's hit
    bool dirty = true;                  ///< an edit since may have changed it
    bool reinterpolate = false;         ///< Interpolated: re-weighted since: interpolate again

    /// Empties the record for the pixel's new value; a Tree pixel's slot stays its own.
    void reset() {
        const std::uint32_t slot = tree;
        *this = PixelRecord{};
        tree = slot;
    }
};
static_assert(sizeof(PixelRecord) <= 64, "a pixel record is read per pixel of every frame");
/// A traced pixel is kept across an edit while its record's scale is at most this many
/// times its new radiance (or τ): the rounding its rest carries, 2^-40 of the scale, stays
/// below a float's of the radiance.
inline constexpr double kKeptRange = 0x1p16;
/// Whether a traced pixel's record may give `radiance` (kKeptRange), channel by channel.
bool keptWithin(const PixelRecord& r, const Color& radiance);
/// A record's scale, from the size (per channel) of what it was computed from: each
/// channel's power of two above it (2^-128 for what is smaller); none where one is 2^127 or
/// more, beyond a float's range, so that the pixel cannot be kept.
std::optional<std::array<std::int8_t, 3>> scaleOf(const Color& size);
/// Whether `v` survives a float with a float's relative precision: 0, or a normal float.
/// For the factors of a product a record keeps apart (ρ_d, a light's diffuse weight): one of
/// 10^-46 would come back 0, however large the other factor grows (a lamp 10^-14 away).
bool keptAsFloats(const Vec3& v);
/// Whether `v` is within a float's range. For the terms a record multiplies only by a
/// light's colour (a specular part, a Tree pixel's unit parts): one of 8·10^39 would come
/// back inf, and a colour of 0 then makes it NaN; one below a float's range loses less
/// than 10^-38, which no colour of at most kMaxColor takes near any bound.
bool fitsFloats(const Vec3& v);
/// The hits of a Tree pixel's ray tree after the eye ray's (which is the record's own):
/// the segments between them and from each to its lit or blocked lights are what an
/// edit's regions are tested against, and their objects whose shading it may change.
struct PixelTree {
    static constexpr int kNodes = 6;
    struct Node {
        std::array<float, 3> p{};  ///< the hit (object ≥ 0)
        std::int32_t object = -1;  ///< −1: the ray left the scene
        std::int8_t parent = -1;   ///< the node the ray left from; −1: the eye ray's hit
        std::uint8_t lights = 0;   ///< lit or blocked lights at the hit
    };
    std::array<Node, kNodes> nodes;
    std::uint8_t count = 0;
};
/// A traced pixel's part of one light, for a light of unit colour: unit = ρ_d·diffuse +
/// specular (ShadeRecord::LightRecord), so a new ρ_d at a Local pixel's hit gives the new
/// unit without a ray. A Tree pixel's unit goes through its tree's reflectances: it is
/// all in `specular`, and `diffuse` is 0.
struct PixelLightPart {
    std::array<float, 3> specular{};
    float diffuse = 0.0f;
};
/// A traced pixel's radiance from its record under `scene`'s colours (`lights` parts).
Color recordedRadiance(const Scene& scene, const PixelRecord& r, const PixelLightPart* parts,
                       int lights);

/// The most lights a pixel record keeps (its light bits are 8 wide): with more, every traced
/// pixel is Traced, and an edit renders the frame again.
inline constexpr int kMaxPixelLights = 8;

/// A Local pixel's hit as the base tracer shaded it, exactly: a moved light is shaded
/// there (relightPixel) and a new ρ_d looked up at its texture coordinates.
struct LocalHit {
    Vec3 p{0.0};
    Vec3 n{0.0};  ///< the surface normal (shading faces it to the eye ray)
    Vec2 uv{0.0};
};

}  // namespace irt
