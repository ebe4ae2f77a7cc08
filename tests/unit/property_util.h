// SPDX-License-Identifier: MIT
//
// What the property tests share: a fast seeded generator and the trial count (10⁶ per
// operation unless IRT_PROPERTY_TRIALS lowers it for a slow build).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>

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

inline int propertyTrials() {
    if (const char* s = std::getenv("IRT_PROPERTY_TRIALS"))
        return std::max(1, std::atoi(s));
    return 1'000'000;
}

}  // namespace irt::testing
