// SPDX-License-Identifier: MIT
//
// The base ray tracer (SPEC 1): Whitted ray tracing with Ward shading, hard shadows,
// reflection, refraction with total internal reflection, textures and a maximum depth.
// It is the reference every interpolated pixel is measured against (SPEC 9), and the
// slow path's shader.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/scene.h"

namespace irt {

/// Rays traced, by kind. Plain counters: each thread owns one and they are summed.
struct RayCounts {
    std::uint64_t eye = 0;
    std::uint64_t shadow = 0;
    std::uint64_t secondary = 0;  ///< reflected and refracted

    RayCounts& operator+=(const RayCounts& o) {
        eye += o.eye;
        shadow += o.shadow;
        secondary += o.secondary;
        return *this;
    }
    std::uint64_t total() const { return eye + shadow + secondary; }
};

/// What shading one hit depended on: the raw material of a ray tree (SPEC 4.1). Filled
/// only when the caller asks for it (the interpolants do; frames of the base tracer don't).
struct ShadeRecord {
    enum class LightStatus : std::uint8_t { Lit, Blocked, FacingAway };
    struct LightRecord {
        LightStatus status = LightStatus::FacingAway;
        int occluder = -1;  ///< Blocked: the object the shadow ray found
        /// Lit: the light's local contribution for a light of unit colour (its falloff,
        /// N·L and the BRDF): the node's local radiance is ambient·ρ_d + Σ colour ⊙ unit.
        Color unit{0.0};
        /// Lit: of `unit`, the diffuse reflectance's weight (N·L and falloff): unit =
        /// ρ_d·diffuse + specular, so a new ρ_d gives the new unit without a ray.
        double diffuse = 0.0;
        /// Lit: of `unit`, the specular term (with its falloff), which ρ_d does not scale.
        Color specular{0.0};
    };
    int object = -1;  ///< −1: the ray hit nothing (background)
    int face = -1;
    int material = -1;
    Vec3 p{0.0};  ///< the hit point
    /// The local shading's diffuse weight W: local = ρ_d ⊙ W + specular, with W = ambient +
    /// Σ unshadowed light colour·N·L·falloff (ρ_d includes any texture).
    Color diffuseWeight{0.0};
    std::vector<LightRecord> lights;  ///< one per scene light, in order
    bool tir = false;
    std::unique_ptr<ShadeRecord> reflected;
    std::unique_ptr<ShadeRecord> refracted;
    /// How many more child nodes the tree may record, shared by all its nodes (null: no
    /// limit). A material that both reflects and refracts doubles the tree at every level,
    /// 2^depth nodes; past the budget the children are shaded but not recorded, and the
    /// count goes below 0, which tells the caller the record is incomplete.
    int* nodesLeft = nullptr;
};

/// The node budget the interpolant renderer gives a ray tree it records: larger trees
/// (a glass sphere in a hall of mirrors at depth 12) are traced, never interpolated or kept.
inline constexpr int kMaxRecordedNodes = 4096;

/// The diffuse reflectance ρ_d of `material` at texture coordinates uv: its diffuse colour
/// times its texture's value there, if it has one.
Color diffuseReflectance(const Scene& scene, int material, const Vec2& uv);

/// Per scene light, its part of the radiance `record` describes for a light of unit colour:
/// the local contributions of the whole ray tree, each times the reflectances on the way
/// (SPEC 8, light re-weighting). Empty when no light reaches any node.
std::vector<Color> unitRadianceByLight(const ShadeRecord& record, const Scene& scene);

class CancelToken;

/// Rays this deep or deeper poll the tracer's cancel token. A frame is cancelled between
/// tiles, and one tile of trees that double at every level down to a deep max_depth (glass
/// inside glass at 40) would otherwise run for hours; a tree above this depth has at most
/// 2^11 rays, and no bundled scene reaches it.
inline constexpr int kCancelPollDepth = 10;

class WhittedTracer {
public:
    /// `cancel` (may be null): once it is cancelled, a ray at kCancelPollDepth or deeper is
    /// shaded locally and its children are not traced, so a cancelled frame ends soon
    /// whatever its trees; truncated() then tells that a result was cut short.
    explicit WhittedTracer(const Scene& scene, const CancelToken* cancel = nullptr)
        : scene_(scene), cancel_(cancel) {}

    /// The cancel token that cuts deep ray trees short (null: none). Between frames only.
    void setCancel(const CancelToken* cancel) { cancel_ = cancel; }
    /// Whether a ray tree was cut short by the cancel token since the tracer was made: the
    /// radiance it gave (and any record of it) is not the base tracer's.
    bool truncated() const { return truncated_.load(std::memory_order_relaxed); }

    /// Radiance along an eye ray (counted as one eye ray).
    Color traceEye(const Ray& ray, RayCounts& counts) const;
    /// Radiance along any ray at recursion depth `depth` (0 = eye). Counts nothing for the
    /// ray itself; counts the shadow and child rays it spawns. Fills `record` if given.
    Color radiance(const Ray& ray, int depth, RayCounts& counts,
                   ShadeRecord* record = nullptr) const;
    /// Radiance leaving a finished hit of `ray` at depth `depth`: local shading plus the
    /// reflected and refracted rays. radiance() is intersect, then this.
    Color shade(const Ray& ray, const Hit& hit, int depth, RayCounts& counts,
                ShadeRecord* record = nullptr) const;
    /// Local shading at a finished hit seen along unit direction I: ambient, then every
    /// unshadowed light's Ward diffuse and specular terms.
    Color shadeLocal(const Hit& hit, const Vec3& I, const Vec3& N, RayCounts& counts,
                     ShadeRecord* record = nullptr) const;

    /// One light's part of shadeLocal at a finished hit, for a light of unit colour before
    /// its falloff.
    struct LightTerm {
        Color term{0.0};  ///< the Ward diffuse and specular terms (ρ_d·N·L + specular)
        double nl = 0.0;  ///< N·L
        double distance = kInfinity;
    };
    /// Light `li`'s part at hit point p of `material` (seen along unit I, normal N facing
    /// it, diffuse reflectance ρ_d there): false when it faces away or its shadow ray is
    /// blocked (the shadow ray is counted), else its term in `out`. Fills `record` (its
    /// status, and when lit its unit part and diffuse weight, falloff included) if given.
    /// `knownLit`: a shadow ray from this very point to this light, unchanged since, found
    /// it clear (and no geometry changed): none is traced.
    bool shadeLight(const Vec3& p, int material, const Vec3& I, const Vec3& N, size_t li,
                    const Color& diffuse, RayCounts& counts, LightTerm* out,
                    ShadeRecord::LightRecord* record = nullptr, bool knownLit = false) const;

    /// The self-intersection offset for rays leaving point p.
    static double rayEpsilon(const Vec3& p);

private:
    const Scene& scene_;
    const CancelToken* cancel_ = nullptr;
    mutable std::atomic<bool> truncated_{false};
};

}  // namespace irt
