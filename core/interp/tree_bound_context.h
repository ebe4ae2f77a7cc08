// SPDX-License-Identifier: MIT
//
// The private workings of TreeBounder (interp/tree_bound.h), shared by its two halves: the
// walk down the ray tree that bounds the radiance (tree_bound.cpp) and the proofs that each
// light's status holds over a node's hits, shadow shafts and umbrae (shadow_bound.cpp).
// Included by those two files only.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "interp/lia_geometry.h"
#include "interp/tree_bound.h"

namespace irt {
namespace bound_detail {

using A = lia::LinearArith;
using T = LinearInterval;

struct Failure {
    SlowReason reason = SlowReason::None;
    const char* detail = nullptr;
};

/// A bundle's radiance, and with the light split (SPEC 8) its light-independent part R and
/// each light's part U_l for a unit colour: total = R + Σ colour_l ⊙ U_l.
struct Radiance {
    std::array<T, 3> total;
    /// With a split: the radiance less its parts by light and its ambient part.
    std::optional<std::array<T, 3>> rest;
    std::vector<std::optional<std::array<T, 3>>> unit;  ///< per scene light; nullopt: none
    /// With a split: per channel, the ambient part for a unit ambient colour (constant).
    std::optional<std::array<T, 3>> ambient;
};

}  // namespace bound_detail

struct TreeBounder::Context {
    using A = bound_detail::A;
    using T = bound_detail::T;
    using Radiance = bound_detail::Radiance;

    Context(const TreeBounder& bounder, const CellRays& rays, const CellSamples& s,
            std::vector<RaySegment>* segs)
        : self(bounder), cell(rays), samples(s), segments(segs), ar{LinearDomain(rays.delta)} {}

    const TreeBounder& self;
    const CellRays& cell;
    const CellSamples& samples;
    /// Where the shafts proven clear (or blocked) go, for the dependencies (SPEC 8); or null.
    std::vector<RaySegment>* segments;
    /// Whether to split the radiance by light (TreeBounder::bound's lightSplit).
    bool split = false;
    A ar;
    bound_detail::Failure failure;
    /// The root's image texture: its diffuse weight W, kept apart from the rest.
    const Texture* texture = nullptr;
    Color tint{0.0};
    int material = -1;  ///< with `texture`: the root's material
    std::optional<std::array<T, 3>> rootWeight;
    /// With the split and `texture`: per scene light, its part of W for a unit colour
    /// (nullopt: the light does not reach the root).
    std::vector<std::optional<T>> rootWeightByLight;
    std::optional<lia::SurfacePoint<A>> rootHit;
    Bounds3 rootHitBox;  ///< the root hits' box (the shadow shafts' start)
    std::optional<UvMap> uvMap;
    /// The root's CSG object and the leaf its face belongs to (null for a primitive).
    const CsgTree* rootCsg = nullptr;
    int rootLeaf = -1;

    void record(const RaySegment& s) {
        if (segments)
            segments->push_back(s);
    }
    bool fail(SlowReason r, const char* detail) {
        if (failure.reason == SlowReason::None)
            failure = {r, detail};
        return false;
    }

    /// The radiance of the bundle b along ray tree t, or nullopt (failure set).
    /// parent: the object the bundle leaves (−1 at the root); insideOf: the solid its
    /// origin is inside (−1: in the open); originBox: where its origins lie.
    std::optional<Radiance> node(const lia::Bundle<A>& b, const RayTree& t, int parent,
                                 int insideOf, const Bounds3& originBox);
    /// Whether every point of box lies in the umbra of some convex occluder of light l (not
    /// `object`): of one for the whole box, or else of one for each half of it, halving
    /// the longer sides up to `splits` times. A ceiling of panels shades a floor cell so:
    /// no one panel holds the cell's whole shadow shaft, but each holds a part's.
    bool umbraCovers(const Bounds3& box, size_t l, int object, std::span<const int> sampled,
                     int splits) const;
    /// Whether one occluder's umbra holds all of box: one of `sampled` (the samples' own
    /// occluders, at the root), or else one of the first objects its shaft may meet.
    bool oneUmbraHolds(const Bounds3& box, size_t l, int object,
                       std::span<const int> sampled) const;
    /// Inside a convex solid: whether its own boundary blocks `light` at every hit.
    bool selfShadowed(int object, const FaceGeometry& face, const lia::SurfacePoint<A>& hit,
                      const Bounds3& hitBox, const Light& light) const;
    /// Whether every light's status in t holds for every hit of the node.
    bool lightsHold(const RayTree& t, int object, const FaceGeometry& face, bool root,
                    bool fromInside, bool planarRoot, const lia::SurfacePoint<A>& hit,
                    const Bounds3& hitBox, std::vector<const Light*>* lit);
};

}  // namespace irt
