// SPDX-License-Identifier: MIT
//
// What the property tests share: a fast seeded generator and the trial count (10⁶ per
// operation unless IRT_PROPERTY_TRIALS lowers it for a slow build); the seeded draws of the
// geometric tests (points of a cell, directions, colours); and the base tracer's local
// shading written out once more, independently, as the reference the bounds must contain.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <random>

#include "interp/radiance_bound.h"
#include "linetree/face_pair.h"
#include "render/shading.h"

namespace irt::testing {

/// SplitMix64: a fast seeded generator (std::mt19937_64 took a third of the run time).
class Rng {
public:
    using result_type = std::uint64_t;
    explicit Rng(std::uint64_t seed) : state_(seed) {}
    static constexpr result_type min() { return 0; }
    static constexpr result_type max() { return ~result_type(0); }
    result_type operator()() {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1).
    double unit() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

private:
    std::uint64_t state_;
};

/// Seeded draws for the geometric property tests (std::mt19937_64, so a seed always gives
/// the same cases).
class Draw {
public:
    explicit Draw(std::uint64_t seed) : rng_(seed) {}
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng_);
    }
    /// A uniformly distributed unit vector.
    Vec3 unitVector() {
        for (;;) {
            const Vec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
            const double l = glm::length(v);
            if (l > 0.1 && l <= 1.0)
                return v / l;
        }
    }
    Color color(double lo, double hi) {
        return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)};
    }
    /// A point of the centred cell box Π[−Δ_j, Δ_j].
    RayCoords point(const RayCoords& delta) {
        RayCoords x;
        for (int j = 0; j < 4; ++j) x[j] = delta[j] * uniform(-1, 1);
        return x;
    }

private:
    std::mt19937_64 rng_;
};

/// WhittedTracer::shadeLocal at a point p with shading normal N (facing −I), every light of
/// `sh` lit: the exact value the radiance bounds must contain.
inline Color referenceLocalShading(const Vec3& p, const Vec3& N, const Vec3& I,
                                   const LocalShading& sh) {
    Color c = sh.ambient * sh.diffuse;
    const bool specular = sh.specular.x > 0.0 || sh.specular.y > 0.0 || sh.specular.z > 0.0;
    for (const Light& light : sh.litLights) {
        Vec3 L;
        double distance = kInfinity;
        if (light.type == LightDesc::Type::Point) {
            const Vec3 d = light.position - p;
            distance = glm::length(d);
            L = d / distance;
        } else {
            L = light.toLight;
        }
        const double nl = wardDiffuse(N, I, L);
        if (nl <= 0.0)
            continue;
        Color term = sh.diffuse * nl;
        if (specular)
            term += sh.specular * wardSpecular(N, I, L, sh.roughness);
        Color lc = light.color;
        if (light.inverseSquare)
            lc /= distance * distance;
        c += lc * term;
    }
    return c;
}

inline int propertyTrials() {
    if (const char* s = std::getenv("IRT_PROPERTY_TRIALS"))
        return std::max(1, std::atoi(s));
    return 1'000'000;
}

}  // namespace irt::testing
