// SPDX-License-Identifier: MIT
//
// Property tests for irt::LinearInterval (SPEC 4.2), one operation at a time. A linear
// interval F = K + Σ M_i x_i promises: for every x in the domain, f(x) = k + Σ m_i x_i for
// some k ∈ K, m_i ∈ M_i that may depend on x. So the most adversarial function F admits picks
// new k and m_i at every point; the per-operation tests do exactly that (IRT_PROPERTY_TRIALS,
// default 10⁶, seeded trials per operation), apply the operation to the chosen values in long
// double, and check the result lies in H.evaluate(x) and in H.range(). Compositions of the
// operations and the error bound are tested in linear_interval_composition_test.cpp.
#include <gtest/gtest.h>

#include "interval_test_util.h"
#include "property_util.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "interval/linear_interval.h"
#include "util/error.h"

namespace irt {
namespace {

using LD = long double;
using LI = LinearInterval;

using testing::checkContains;
using testing::describe;
using testing::FailureLog;
using testing::kN;
using testing::logUniform;
using testing::Point;
using testing::propertyTrials;
using testing::randomDomain;
using testing::randomPoint;
using testing::Rng;
using testing::uniform;
using testing::wardExact;

/// A real number in i, as a long double: an end or anywhere between.
LD randomIn(const Interval& i, Rng& rng) {
    const LD lo = i.lower(), hi = i.upper();
    switch (rng() % 3) {
        case 0:
            return lo;
        case 1:
            return hi;
        default:
            return std::clamp(lo + static_cast<LD>(uniform(rng, 0.0, 1.0)) * (hi - lo), lo, hi);
    }
}

/// One value that F admits at x, with k and m_i chosen afresh (the worst case of the reading).
LD admittedValue(const LI& f, const Point& x, Rng& rng) {
    LD v = randomIn(f.constantTerm(), rng);
    for (int i = 0; i < kN; ++i) v += randomIn(f.coefficient(i), rng) * static_cast<LD>(x[i]);
    return v;
}

/// An interval near magnitude s of a chosen kind: a point, straddling 0, tiny, or general.
Interval randomCoefficient(Rng& rng, double s) {
    const double sign = (rng() & 1) ? -1.0 : 1.0;
    const double a = sign * s * uniform(rng, 0.0, 1.0);
    switch (rng() % 6) {
        case 0:
            return Interval(a);
        case 1:
            return Interval(-s * uniform(rng, 0.0, 1.0), s * uniform(rng, 0.0, 1.0));
        case 2:
            return Interval(a, a + std::ldexp(a, -static_cast<int>(10 + rng() % 40)));
        case 3:
            return Interval();
        default:
            return Interval(a, sign * s * uniform(rng, 0.0, 1.0));
    }
}

/// K around centre with a random relative width, and M_i such that Σ |M_i|Δ_i ≲ spread.
LI randomLinear(Rng& rng, const LinearDomain& dom, double centre, double spread) {
    Interval k(centre);
    switch (rng() % 4) {
        case 0:
            break;
        case 1:
            k = Interval(centre, centre * (1.0 + logUniform(rng, 1e-15, 1e-1)));
            break;
        default: {
            const double w = spread * uniform(rng, 0.0, 0.5);
            k = Interval(centre - w * uniform(rng, 0.0, 1.0), centre + w * uniform(rng, 0.0, 1.0));
        }
    }
    std::array<Interval, kN> m;
    for (int i = 0; i < kN; ++i) {
        const double d = dom.delta(i);
        m[i] = randomCoefficient(rng, d > 0.0 ? spread / (kN * d) : logUniform(rng, 1e-3, 1e3));
    }
    return LI::affine(dom, k, m);
}

double randomSigned(Rng& rng, double lo, double hi) {
    return ((rng() & 1) ? -1.0 : 1.0) * logUniform(rng, lo, hi);
}

using Maker = std::function<LI(Rng&, const LinearDomain&)>;

/// Unary operation h = op(f): whenever defined(R_f) is false the result must be unbounded;
/// otherwise every admitted value of f must map into H.
void checkUnaryOp(std::uint64_t seed, const Maker& make, const std::function<LI(const LI&)>& op,
                  const std::function<LD(LD)>& exact,
                  const std::function<bool(const Interval&)>& defined) {
    Rng rng(seed);
    FailureLog log;
    long checked = 0;
    const int trials = propertyTrials();
    for (int t = 0; t < trials; ++t) {
        const LinearDomain dom = randomDomain(rng);
        const LI f = make(rng, dom);
        const LI h = op(f);
        if (!defined(f.range())) {
            if (h.isBounded())
                log.fail("bounded result outside the domain: " + describe(f));
            if (std::isfinite(h.errorBound()))
                log.fail("finite bound: " + describe(f));
            continue;
        }
        if (!h.isBounded())
            continue;
        ++checked;
        for (int p = 0; p < 3; ++p) {
            const Point x = randomPoint(dom, rng);
            const LD v = admittedValue(f, x, rng);
            checkContains(h, x, exact(v), log, [&] { return "f: " + describe(f); });
        }
    }
    EXPECT_EQ(log.failures, 0) << log.first;
    EXPECT_GT(checked, trials / 2) << "too few bounded trials to mean anything";
}

void checkBinaryOp(std::uint64_t seed, const Maker& make,
                   const std::function<LI(const LI&, const LI&)>& op,
                   const std::function<LD(LD, LD)>& exact) {
    Rng rng(seed);
    FailureLog log;
    long checked = 0;
    const int trials = propertyTrials();
    for (int t = 0; t < trials; ++t) {
        const LinearDomain dom = randomDomain(rng);
        const LI f = make(rng, dom), g = make(rng, dom);
        const LI h = op(f, g);
        if (!h.isBounded())
            continue;
        ++checked;
        for (int p = 0; p < 3; ++p) {
            const Point x = randomPoint(dom, rng);
            const LD a = admittedValue(f, x, rng), b = admittedValue(g, x, rng);
            checkContains(h, x, exact(a, b), log,
                          [&] { return "f: " + describe(f) + " g: " + describe(g); });
        }
    }
    EXPECT_EQ(log.failures, 0) << log.first;
    EXPECT_GT(checked, trials * 9 / 10);
}

/// Operands over many decades, straddling 0 or not.
LI anyLinear(Rng& rng, const LinearDomain& dom) {
    const double centre = rng() % 8 == 0 ? 0.0 : randomSigned(rng, 1e-9, 1e9);
    return randomLinear(rng, dom, centre, std::abs(centre) * logUniform(rng, 1e-9, 10.0) + 1e-12);
}

/// Operands whose range is positive in most trials and reaches 0 in some.
LI mostlyPositive(Rng& rng, const LinearDomain& dom) {
    const double centre = logUniform(rng, 1e-6, 1e6);
    return randomLinear(rng, dom, centre, centre * logUniform(rng, 1e-9, 3.0));
}

TEST(LinearIntervalTest, DomainRejectsBadHalfWidths) {
    EXPECT_THROW(LinearDomain({1.0, -0.1, 0.0, 0.0}), Error);
    EXPECT_THROW(LinearDomain({1.0, std::nan(""), 0.0, 0.0}), Error);
    EXPECT_THROW(LinearDomain({1.0, std::numeric_limits<double>::infinity(), 0.0, 0.0}), Error);
    EXPECT_NO_THROW(LinearDomain({0.0, 0.0, 0.0, 0.0}));
}

TEST(LinearIntervalTest, OperandsMustShareTheDomain) {
    const LI f = LI::variable(LinearDomain({0.5, 0.5, 0.5, 0.5}), 0);
    const LI g = LI::variable(LinearDomain({0.5, 0.5, 0.5, 0.25}), 0);
    EXPECT_DEBUG_DEATH(static_cast<void>(f + g), "domain");
    EXPECT_DEBUG_DEATH(static_cast<void>(f * g), "domain");
}

TEST(LinearIntervalTest, ConstantsAndVariables) {
    const LinearDomain dom({0.5, 0.25, 2.0, 0.0});
    const LI c = LI::constant(dom, Interval(1.0, 3.0));
    EXPECT_EQ(c.range(), Interval(1.0, 3.0));
    EXPECT_EQ(c.errorBound(), c.constantTerm().width());
    const LI x2 = LI::variable(dom, 2);
    EXPECT_EQ(x2.coefficient(2), Interval(1.0));
    EXPECT_EQ(x2.coefficient(0), Interval());
    EXPECT_TRUE(x2.range().contains(Interval(-2.0, 2.0)));
    EXPECT_LE(x2.range().width(), 4.0 * (1.0 + 1e-15));
    // An affine function is interpolated exactly: its bound is only rounding.
    const LI affine = x2 * 3.0 + LI::variable(dom, 0) * -2.0 + 1.0;
    EXPECT_LT(affine.errorBound(), 1e-14);
    EXPECT_EQ(LI::unbounded(dom).errorBound(), std::numeric_limits<double>::infinity());
    EXPECT_FALSE(LI::unbounded(dom).range().isBounded());
}

TEST(LinearIntervalTest, SumContainsAdmittedValues) {
    checkBinaryOp(
        100, anyLinear, [](const LI& f, const LI& g) { return f + g; },
        [](LD a, LD b) { return a + b; });
}

TEST(LinearIntervalTest, DifferenceContainsAdmittedValues) {
    checkBinaryOp(
        101, anyLinear, [](const LI& f, const LI& g) { return f - g; },
        [](LD a, LD b) { return a - b; });
}

TEST(LinearIntervalTest, ProductContainsAdmittedValues) {
    checkBinaryOp(
        102, anyLinear, [](const LI& f, const LI& g) { return f * g; },
        [](LD a, LD b) { return a * b; });
}

TEST(LinearIntervalTest, QuotientContainsAdmittedValues) {
    checkBinaryOp(
        103, mostlyPositive, [](const LI& f, const LI& g) { return f / g; },
        [](LD a, LD b) { return a / b; });
}

TEST(LinearIntervalTest, ScalarOperationsContainAdmittedValues) {
    Rng rng(104);
    FailureLog log;
    for (int t = 0; t < propertyTrials(); ++t) {
        const LinearDomain dom = randomDomain(rng);
        const LI f = anyLinear(rng, dom);
        const Interval s = randomCoefficient(rng, logUniform(rng, 1e-6, 1e6));
        const double d = randomSigned(rng, 1e-6, 1e6);
        const Point x = randomPoint(dom, rng);
        const LD v = admittedValue(f, x, rng), sv = randomIn(s, rng);
        checkContains(f * s, x, v * sv, log, [] { return "f*S"; });
        checkContains(f + s, x, v + sv, log, [] { return "f+S"; });
        checkContains(s - f, x, sv - v, log, [] { return "S-f"; });
        checkContains(f * d, x, v * d, log, [] { return "f*d"; });
        checkContains(f / d, x, v / d, log, [] { return "f/d"; });
        checkContains(-f, x, -v, log, [] { return "-f"; });
    }
    EXPECT_EQ(log.failures, 0) << log.first;
}

TEST(LinearIntervalTest, SquareContainsAdmittedValuesAndBeatsProduct) {
    checkUnaryOp(
        105, anyLinear, [](const LI& f) { return sqr(f); }, [](LD a) { return a * a; },
        [](const Interval&) { return true; });
    // With K straddling 0, sqr(K) ≥ 0 where K·K is not.
    const LinearDomain dom({0.5, 0.5, 0.0, 0.0});
    const LI f = LI::variable(dom, 0) - LI::variable(dom, 1) + Interval(-0.1, 0.1);
    EXPECT_LT(sqr(f).errorBound(), (f * f).errorBound());
    EXPECT_GE(sqr(f).constantTerm().lower(), -0.5 - 1e-12);
    EXPECT_LT((f * f).constantTerm().lower(), -0.5 - 0.005);
}

TEST(LinearIntervalTest, ReciprocalContainsAdmittedValues) {
    auto make = [](Rng& rng, const LinearDomain& dom) {
        const double centre = randomSigned(rng, 1e-6, 1e6);
        return randomLinear(rng, dom, centre, std::abs(centre) * logUniform(rng, 1e-9, 3.0));
    };
    auto excludesZero = [](const Interval& r) { return !r.containsZero(); };
    checkUnaryOp(
        106, make, [](const LI& f) { return reciprocal(f); }, [](LD a) { return 1 / a; },
        excludesZero);
    checkUnaryOp(
        107, make, [](const LI& f) { return reciprocalTaylor(f); }, [](LD a) { return 1 / a; },
        excludesZero);
}

TEST(LinearIntervalTest, SqrtContainsAdmittedValues) {
    checkUnaryOp(
        108, mostlyPositive, [](const LI& f) { return sqrt(f); }, [](LD a) { return std::sqrt(a); },
        [](const Interval& r) { return r.isAbove(0.0); });
}

TEST(LinearIntervalTest, RsqrtContainsAdmittedValues) {
    checkUnaryOp(
        109, mostlyPositive, [](const LI& f) { return rsqrt(f); },
        [](LD a) { return 1 / std::sqrt(a); }, [](const Interval& r) { return r.isAbove(0.0); });
}

TEST(LinearIntervalTest, ExpContainsAdmittedValues) {
    auto make = [](Rng& rng, const LinearDomain& dom) {
        return randomLinear(rng, dom, uniform(rng, -40.0, 40.0), logUniform(rng, 1e-9, 4.0));
    };
    checkUnaryOp(
        110, make, [](const LI& f) { return exp(f); }, [](LD a) { return std::exp(a); },
        [](const Interval&) { return true; });
}

TEST(LinearIntervalTest, WardExponentialContainsAdmittedValues) {
    // u = N·H in (0, 1], often within a hair of 1 where the specular peak is.
    Rng sigmas(111);
    double sigma = 0.1;
    auto make = [&sigma, &sigmas](Rng& rng, const LinearDomain& dom) {
        sigma = logUniform(sigmas, 0.02, 1.0);
        const double centre =
            rng() % 3 == 0 ? 1.0 - logUniform(rng, 1e-12, 1e-2) : uniform(rng, 0.02, 1.0);
        return randomLinear(rng, dom, centre, centre * logUniform(rng, 1e-9, 1.0));
    };
    checkUnaryOp(
        112, make, [&sigma](const LI& f) { return wardExponential(f, sigma); },
        [&sigma](LD u) { return wardExact(u, sigma); },
        [](const Interval& r) { return r.isAbove(0.0); });
    const LinearDomain dom({0.1, 0.0, 0.0, 0.0});
    EXPECT_THROW(wardExponential(LI::variable(dom, 0) + 0.5, -1.0), Error);
}

}  // namespace
}  // namespace irt
