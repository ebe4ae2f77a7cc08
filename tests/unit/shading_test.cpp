// SPDX-License-Identifier: MIT
// Ward shading and child-ray directions against their closed forms.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "render/shading.h"

namespace irt {
namespace {

Vec3 randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    return glm::normalize(Vec3(n(rng), n(rng), n(rng)));
}

// The same lobe written through the half-angle δ: exp(−tan²δ / σ²) / (4σ²) · √(cosθi/cosθo).
double wardByHalfAngle(const Vec3& N, const Vec3& I, const Vec3& L, double sigma) {
    const Vec3 V = -I;
    const Vec3 H = glm::normalize(L + V);
    const double delta = std::acos(std::clamp(glm::dot(N, H), -1.0, 1.0));
    const double tan2 = std::tan(delta) * std::tan(delta);
    return std::exp(-tan2 / (sigma * sigma)) / (4 * sigma * sigma) *
           std::sqrt(glm::dot(N, L) / glm::dot(N, V));
}

TEST(Ward, SpecularMatchesHalfAngleForm) {
    std::mt19937_64 rng(7);
    int checked = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 N = randomUnit(rng), I = randomUnit(rng), L = randomUnit(rng);
        const double sigma = 0.05 + 0.5 * std::uniform_real_distribution<>(0, 1)(rng);
        const double got = wardSpecular(N, I, L, sigma);
        if (glm::dot(N, L) <= 0 || glm::dot(N, -I) <= 0) {
            EXPECT_EQ(got, 0.0);
            continue;
        }
        const double want = wardByHalfAngle(N, I, L, sigma);
        EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, want));
        ++checked;
    }
    EXPECT_GT(checked, 3000);
}

TEST(Ward, MirrorConfigurationPeaksAtOneOverFourSigmaSquared) {
    // L is the mirror of −I about N, so H = N: exp(0) = 1 and √(N·L / N·V) = 1.
    const Vec3 N(0, 0, 1);
    const Vec3 I = glm::normalize(Vec3(1, 0, -1));
    const Vec3 L = glm::normalize(Vec3(1, 0, 1));
    for (double sigma : {0.05, 0.1, 0.3}) {
        EXPECT_NEAR(wardSpecular(N, I, L, sigma), 1.0 / (4 * sigma * sigma), 1e-9);
    }
}

TEST(Ward, DiffuseIsCosineOnlyOnTheLitSide) {
    const Vec3 N(0, 1, 0), I(0, -1, 0);
    EXPECT_DOUBLE_EQ(wardDiffuse(N, I, glm::normalize(Vec3(1, 1, 0))), std::sqrt(0.5));
    EXPECT_EQ(wardDiffuse(N, I, Vec3(0, -1, 0)), 0.0);
    EXPECT_EQ(wardDiffuse(N, Vec3(0, 1, 0), Vec3(0, 1, 0)), 0.0);  // viewer behind
}

TEST(Refraction, SnellsLawHolds) {
    std::mt19937_64 rng(11);
    const Vec3 N(0, 0, 1);
    for (int trial = 0; trial < 10000; ++trial) {
        Vec3 I = randomUnit(rng);
        if (I.z > -1e-3)
            I.z = -std::abs(I.z) - 1e-3;
        I = glm::normalize(I);
        const double eta = 0.5 + std::uniform_real_distribution<>(0, 1.5)(rng);
        const double sinI = std::sqrt(1 - I.z * I.z);
        const auto T = refractDir(I, N, eta);
        if (eta * sinI > 1.0) {
            EXPECT_FALSE(T.has_value());
            continue;
        }
        ASSERT_TRUE(T.has_value());
        const double sinT = std::sqrt(std::max(0.0, 1 - T->z * T->z));
        EXPECT_NEAR(sinT, eta * sinI, 1e-9);
        EXPECT_LT(T->z, 0.0);  // continues through the surface
        // I, N and T are coplanar.
        EXPECT_NEAR(glm::dot(glm::cross(I, N), *T), 0.0, 1e-9);
    }
}

TEST(Refraction, CriticalAngleOfGlass) {
    // Leaving glass (η = 1.5) into air: TIR beyond asin(1/1.5) ≈ 41.81°.
    const Vec3 N(0, 0, 1);
    const double critical = std::asin(1.0 / 1.5);
    auto dir = [](double angle) { return Vec3(std::sin(angle), 0, -std::cos(angle)); };
    EXPECT_TRUE(refractDir(dir(critical - 1e-6), N, 1.5).has_value());
    EXPECT_FALSE(refractDir(dir(critical + 1e-6), N, 1.5).has_value());
}

TEST(Reflection, MirrorsAboutTheNormal) {
    const Vec3 r = reflectDir(glm::normalize(Vec3(1, -2, 0)), Vec3(0, 1, 0));
    EXPECT_NEAR(r.x, 1 / std::sqrt(5.0), 1e-12);
    EXPECT_NEAR(r.y, 2 / std::sqrt(5.0), 1e-12);
}

}  // namespace
}  // namespace irt
