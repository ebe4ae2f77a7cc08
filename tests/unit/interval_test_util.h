// SPDX-License-Identifier: MIT
//
// What the interval property tests share. For interval_test.cpp and the linear interval
// tests alike: containment of a long double value, the failure log that keeps 10⁶ trials
// quiet, and the Ward exponential computed exactly. For the two linear interval files
// (linear_interval_test.cpp, linear_interval_composition_test.cpp): the seeded draws of
// domains and of points in them, and the containment check of H at a point, which reports
// H whole on failure.
#pragma once

#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "interval/interval.h"
#include "interval/linear_interval.h"
#include "property_util.h"

namespace irt::testing {

inline bool containsLD(const Interval& i, long double v) {
    return static_cast<long double>(i.lower()) <= v && v <= static_cast<long double>(i.upper());
}

/// Counts failures and keeps the first message, so that 10⁶ trials stay quiet and fast.
struct FailureLog {
    long failures = 0;
    std::string first;
    void fail(const std::string& what) {
        if (failures++ == 0)
            first = what;
    }
};

/// The Ward exponential exp((1 − 1/u²)/σ²), in long double.
inline long double wardExact(long double u, long double sigma) {
    return std::exp((1 - 1 / (u * u)) / (sigma * sigma));
}

// The linear interval tests: a point x of the 4-dimensional domain.
using Point = std::array<double, 4>;
inline constexpr int kN = 4;

inline double uniform(Rng& rng, double lo, double hi) {
    return lo + (hi - lo) * rng.unit();
}
inline double logUniform(Rng& rng, double lo, double hi) {
    return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

/// Half-widths over many decades, sometimes exactly 0 or an exact eighth.
inline LinearDomain randomDomain(Rng& rng, double lo = 1e-6, double hi = 1.0) {
    std::array<double, kN> d;
    for (double& v : d) {
        switch (rng() % 8) {
            case 0:
                v = 0.0;
                break;
            case 1:
                v = static_cast<double>(1 + rng() % 8) / 8.0 * hi;
                break;
            default:
                v = logUniform(rng, lo, hi);
        }
    }
    return LinearDomain(d);
}

/// A point of the domain: each coordinate an end, the centre, or anywhere between.
inline Point randomPoint(const LinearDomain& dom, Rng& rng) {
    Point x;
    for (int i = 0; i < kN; ++i) {
        const double d = dom.delta(i);
        switch (rng() % 5) {
            case 0:
                x[i] = -d;
                break;
            case 1:
                x[i] = d;
                break;
            case 2:
                x[i] = 0.0;
                break;
            default:
                x[i] = uniform(rng, -1.0, 1.0) * d;
        }
    }
    return x;
}

inline std::string describe(const LinearInterval& f) {
    std::ostringstream os;
    os << "K=" << f.constantTerm();
    for (int i = 0; i < kN; ++i)
        os << " M" << i << "=" << f.coefficient(i) << "(D=" << f.domain().delta(i) << ")";
    return os.str();
}

inline std::string describePoint(const Point& x, long double exact, const LinearInterval& h) {
    std::ostringstream os;
    os.precision(21);
    os << "x=(" << x[0] << "," << x[1] << "," << x[2] << "," << x[3] << ") exact=" << exact
       << " H(x)=" << h.evaluate(x) << " range=" << h.range() << " H: " << describe(h);
    return os.str();
}

/// Context is a callable giving the message prefix, built only on failure.
template <typename Context>
void checkContains(const LinearInterval& h, const Point& x, long double exact, FailureLog& log,
                   Context&& context) {
    if (!containsLD(h.evaluate(x), exact) || !containsLD(h.range(), exact))
        log.fail(std::string(context()) + " " + describePoint(x, exact, h));
}

}  // namespace irt::testing
