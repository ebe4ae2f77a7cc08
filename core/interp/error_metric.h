// SPDX-License-Identifier: MIT
//
// SPEC 9's error metric, in the one place both sides of the promise read it: the bound
// that accepts an interpolant (radiance_bound.h, tree_bound.h) and the check of a frame
// against the base tracer (verify.h).
#pragma once

namespace irt {

/// τ, the metric's radiance floor: a pixel channel is over the bound where
/// |L_interp − L_base| > ε·max(L_base, τ).
constexpr double kTau = 1.0 / 255.0;

/// The ε an interpolant's bound must meet so that its pixels meet ε once both images hold
/// float radiance. Rounding each image to 24 bits moves a value L by at most 2^-24·L, so
///   |fl(L̃) − fl(L)| ≤ |L̃ − L| + 2^-24·(|L̃| + L)  and  max(fl(L), τ) ≥ (1 − 2^-24)·max(L, τ).
/// With M = max(L, τ) ≥ L and a bound |L̃ − L| ≤ ε'·M, the pixel meets ε where
/// ε'·(1 + 2^-24) ≤ ε·(1 − 2^-24) − 2^-23. ε' = ε·(1 − 10^-4) − 2^-22 is inside that with
/// room for the verifier's double arithmetic. The absolute term matters at small ε: a
/// reserve relative to ε alone falls short below ε ≈ 1.2e-3. At ε ≤ 2^-22 (≈ 2.4e-7) it is
/// ≤ 0, and no interpolant is valid: every pixel is traced.
constexpr double boundEpsilon(double epsilon) {
    return epsilon * (1.0 - 1e-4) - 0x1p-22;
}

}  // namespace irt
