// SPDX-License-Identifier: MIT
//
// The whole of SPEC 4 for one linetree cell whose 16 extremal rays share one ray tree:
// whether interpolating its samples stays within ε of the base ray tracer for every ray of
// the cell, and by how much it may stray.
//
// The bound follows the ray tree. At the root, the cell's own lines meet the face of its
// object (coverage proven by interp/coverage.h); at each child, the reflected or refracted
// bundle leaves the parent's hit points, meets the child's face (its point proven on the
// face, the root of the right side taken, nothing else in the segment shaft between the two
// hit regions) or leaves the scene (nothing in the swept shaft). Every node's local shading
// and every child's direction are linear intervals over the cell's own variables, so the
// radiance of the whole tree is one linear interval per channel, L(x) = K + Σ M_i x_i:
//   L = ρ_d ⊙ W + S + k_r ⊙ L_reflected + k_t ⊙ L_refracted   (k_r += k_t on TIR).
// The error of interpolating exact samples is then width(K) + Σ width(M_i)·Δ_i (SPEC 4.2).
// At every node: each lit light's shadow shaft must be clear of other objects, each blocked
// light must provably stay blocked (the umbra of one occluder holds the node's hit region),
// each light facing away must face away everywhere; a refracted bundle must keep clear of
// the critical angle (k = 1 − η²(1 − cos²θ) > 0 over the cell), and a TIR node must stay
// totally reflecting (k < 0). Only convex primitives are followed (a line meets one in a
// single interval, which is what makes the first hit provable), and, at the root only, a
// face of a CSG object, which is a face of one of its convex leaves and whose coverage is
// proven part by part (coverage.h); anything else is refused.
//
// Textures on the root's planar face (SPEC 4.2, textures): the radiance arriving at the
// surface is interpolated apart from the texture, W (the diffuse weight) and S (the rest),
// and the lookup happens after interpolation, at the pixel's own (u,v): its traced hit's,
// or where its ray meets the face's plane (TexturedSamples::uvAlong; the (u,v) is affine
// in the point on a planar face). Going beyond SPEC 4.2, which interpolates (u,v) too and
// so must hold its error under half a texel, nothing of T is interpolated, and
//   |T(uv)·ρ_d·W̃ + S̃ − T(uv)·ρ_d·W − S| ≤ ρ_d·max T·e_W + e_S,
// with max T over the texels the cell's (u,v) reach (a checker: its brighter colour).
#pragma once

#include <array>
#include <optional>

#include "interp/coverage.h"
#include "interp/interpolant.h"
#include "interp/object_bvh.h"
#include "interp/ray_tree.h"
#include "interp/segment_tree.h"
#include "interp/texture_bound.h"
#include "interp/uv_map.h"
#include "render/scene.h"

namespace irt {

/// The verdict on one cell.
struct TreeBound {
    bool valid = false;
    SlowReason reason = SlowReason::None;  ///< why not valid
    const char* detail = nullptr;          ///< finer reason (a static string)
    /// The largest per-channel error bound, and per axis the largest width(M_i)·Δ_i (the
    /// four-way split). Infinite when the radiance could not be bounded.
    double error = kInfinity;
    std::array<double, 4> axisError{kInfinity, kInfinity, kInfinity, kInfinity};
    /// The root's image texture, when its lookup happens after interpolation: then the
    /// interpolant must store the samples' diffuse weight, rest and (u,v) separately.
    const Texture* texture = nullptr;
    Color textureTint{0.0};          ///< ρ_d of the root's material (the texture multiplies it)
    UvMap uvMap;                     ///< with `texture`: the root face's plane and its (u,v) map
    int textureMaterial = -1;        ///< with `texture`: the root's material
    TextureBoundParts textureParts;  ///< with `texture`: what boundTexture takes
    /// With splitLights, the radiance's parts by light (LightSplit without its samples;
    /// with `texture`, W's and S's parts apart).
    std::optional<LightSplit> lightSplit;
    /// A box holding the first hit on the object of every ray of the cell (valid bounds).
    Bounds3 rootHits;
};

/// What the bound needs of the 16 samples beyond their shared ray tree.
struct CellSamples {
    std::array<Vec2, 16> uv{};  ///< at the root hit
    /// Per sample and scene light, the object a blocked shadow ray found at the root.
    std::array<const std::vector<int>*, 16> occluders{};
};

class TreeBounder {
public:
    TreeBounder(const Scene& scene, const ObjectBvh& bvh) : scene_(scene), bvh_(bvh) {}

    /// The bound for `cell` of `object`, whose samples all have ray tree `tree`. epsilon is
    /// the relative tolerance of SPEC 9 (already reduced by any reserve); with
    /// skipNonlinearity (UNSAFE, a demonstration only) the tolerance test is skipped.
    /// With `segments`, appends the world-space regions the verdict relies on (the shadow
    /// shafts of lit and blocked lights, the reflected and refracted bundles' shafts) for
    /// the dependency index (SPEC 8, interp/segment_tree.h); complete when valid. With
    /// splitLights, also the bound's parts by light (TreeBound::lightSplit).
    TreeBound bound(const CellRays& cell, int object, const RayTree& tree,
                    const CellSamples& samples, double epsilon, bool skipNonlinearity,
                    std::vector<RaySegment>* segments = nullptr, bool splitLights = false) const;

    /// Whether every point of `hits` is shadowed from `light` by object `occluder`.
    bool umbraHolds(const Bounds3& hits, const Light& light, int occluder) const;

private:
    struct Context;
    const Scene& scene_;
    const ObjectBvh& bvh_;
};

}  // namespace irt
