// SPDX-License-Identifier: MIT
//
// Ward isotropic shading and the Whitted child-ray directions (SPEC 1), as pure functions
// so the tests can check them against the formulas and the interval code can mirror them.
// With N the unit normal, I the unit incident direction and L the unit vector towards the
// light, H = (L − I)/|L − I|:
//   diffuse  R_d = ρ_d (N·L)
//   specular R_s = ρ_s / (4σ²) · exp((1 − 1/(N·H)²)/σ²) · sqrt((N·L) / (N·(−I)))
// both only where N·L > 0 and N·(−I) > 0. The factor 1/π of Ward's BRDF is folded into ρ_s.
#pragma once

#include <cmath>
#include <optional>

#include "geometry/ray.h"

namespace irt {

/// Ward's specular lobe for one light, as a scalar factor of ρ_s; 0 outside its domain.
inline double wardSpecular(const Vec3& N, const Vec3& I, const Vec3& L, double sigma) {
    const double nl = glm::dot(N, L);
    const double nv = -glm::dot(N, I);
    if (nl <= 0.0 || nv <= 0.0)
        return 0.0;
    const Vec3 h = L - I;
    const double len = glm::length(h);
    if (len == 0.0)
        return 0.0;
    const double nh = glm::dot(N, h) / len;
    if (nh <= 0.0)
        return 0.0;
    const double s2 = sigma * sigma;
    return std::exp((1.0 - 1.0 / (nh * nh)) / s2) / (4.0 * s2) * std::sqrt(nl / nv);
}

/// Lambert's factor N·L, 0 where the light is behind the surface or the viewer is.
inline double wardDiffuse(const Vec3& N, const Vec3& I, const Vec3& L) {
    const double nl = glm::dot(N, L);
    return (nl > 0.0 && -glm::dot(N, I) > 0.0) ? nl : 0.0;
}

/// Mirror direction of unit I about unit N.
inline Vec3 reflectDir(const Vec3& I, const Vec3& N) {
    return I - 2.0 * glm::dot(N, I) * N;
}

/// Refracted direction of unit I through a surface with unit normal N facing against I
/// (N·I < 0), for eta = η_incident / η_transmitted; nullopt on total internal reflection.
/// Formed from I's part along the surface, T = I + cosI · N (|T| = sin θi): the result is
/// eta · T − cosT · N. The textbook eta · I + (eta · cosI − cosT) · N cancels for a large
/// eta near normal incidence (an ior of 10¹⁷ gave a zero vector, then NaN), and sin θi
/// taken as √(1 − cos²θi) loses a tilt below 10⁻⁸ that |T| keeps.
/// With eta = 1 (a flat object's plane) it is I itself, as the tree bound assumes.
inline std::optional<Vec3> refractDir(const Vec3& I, const Vec3& N, double eta) {
    if (eta == 1.0)
        return I;
    const double cosI = -glm::dot(N, I);
    const Vec3 tangent = I + cosI * N;
    const double sinT = eta * glm::length(tangent);
    if (!(sinT <= 1.0))
        return std::nullopt;  // total internal reflection
    const double cosT = std::sqrt(1.0 - sinT * sinT);
    return glm::normalize(eta * tangent - cosT * N);
}

}  // namespace irt
