// SPDX-License-Identifier: MIT
//
// The nonlinearity bound of SPEC 4.2 for one linetree cell: how far quadrilinear
// interpolation of the 16 corner samples can stray from the exact local radiance (ambient
// plus Ward diffuse and specular of the unshadowed lights, the base tracer's shadeLocal in
// render/whitted.cpp) over every ray of the cell.
//
// The radiance is evaluated once in linear interval arithmetic (interval/linear_interval.h)
// over the cell's centred variables x = (a,b,c,d) − centre: the incident direction I and the
// front-face point o are affine in x; the hit point p = o + t·I takes the exact t (the plane
// equation, or the near root of the sphere's quadratic); N, L, H, V and the shading follow.
// Each operation keeps the containment f(x) ∈ K + Σ M_i x_i, so
//   e = width(K) + Σ_i width(M_i)·Δ_i  ≥  max over the cell of |f − f̃|,
// f̃ the quadrilinear interpolant of exact samples (proof at the top of linear_interval.h).
// Anything the arithmetic cannot bound (a grazing plane, a silhouette, a light at the
// terminator, an overflow) makes the cell "not bounded": it is ray-traced instead.
//
// The bound is of the exact function; the renderer's samples carry double rounding (about
// 1e-15 relative), far below any usable ε. Reflection, refraction and textures are not
// bounded here (the caller must not interpolate cells whose ray trees have them).
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <vector>

#include "interp/coverage.h"
#include "interp/error_metric.h"
#include "interval/interval.h"
#include "render/scene.h"

namespace irt {

/// What the 16 ray trees of a cell agree on at the face: the material and the lights.
struct LocalShading {
    Color diffuse{0.0};      ///< ρ_d (no texture)
    Color specular{0.0};     ///< ρ_s; black skips the specular term, as the base tracer does
    double roughness = 0.1;  ///< σ > 0
    Color ambient{0.0};      ///< k_a (the scene's ambient colour)
    /// The lights that reach every ray of the cell (shadows already ruled out by culling).
    std::vector<Light> litLights;
};

struct CellBound {
    bool bounded = false;
    const char* why = nullptr;  ///< why not bounded, a static string (for statistics)
    /// Radiance range over the cell, per channel.
    std::array<Interval, 3> range{};
    /// e = width(K) + Σ_i width(M_i)·Δ_i per channel (infinite when not bounded).
    std::array<double, 3> error{kInfinity, kInfinity, kInfinity};
    /// Per axis, the largest over the channels of width(M_i)·Δ_i (the four-way split).
    std::array<double, 4> axisError{kInfinity, kInfinity, kInfinity, kInfinity};
    /// A box holding every hit point of the cell's rays on the face's surface (empty when not
    /// bounded).
    Bounds3 hitBounds;
};

/// The nonlinearity bound of the cell's local radiance on `face` (SPEC 4.2). Requires every
/// N·I, N·L (each lit light), N·V, N·H to keep a strict sign over the cell, and the sphere's
/// discriminant to stay > 0; otherwise not bounded, with `why` saying which failed.
CellBound boundLocalRadiance(const CellRays& cell, const FaceGeometry& face,
                             const LocalShading& shading);

/// The same radiance evaluated with plain Intervals over the whole cell, per channel: the
/// constant-interval bound (its width) that the paper's Fig. 16 compares against. nullopt
/// where boundLocalRadiance would refuse for the same kind of reason.
std::optional<std::array<Interval, 3>> intervalLocalRadiance(const CellRays& cell,
                                                             const FaceGeometry& face,
                                                             const LocalShading& shading);

/// The SPEC 9 acceptance test: bounded and, per channel, error ≤ ε·max(lower(range), τ) with
/// τ = 1/255. Since every base radiance L of the cell is ≥ lower(range), this implies
/// |L_interp − L| ≤ ε·max(L, τ) at every ray of the cell.
bool withinTolerance(const CellBound& bound, double epsilon);

/// SPEC 9 for one channel: an error bound `error` is allowed where every base radiance of
/// the cell is at least `lower`. Rounded down, so that a rounding of the product cannot
/// accept a cell; this gives |L̃ − L| ≤ ε·max(L, τ).
inline bool channelWithinTolerance(double error, double lower, double epsilon) {
    return error <= nextDown(epsilon * std::max(lower, kTau));
}

}  // namespace irt
