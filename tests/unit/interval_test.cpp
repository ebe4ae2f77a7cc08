// SPDX-License-Identifier: MIT
//
// Property tests for irt::Interval, in the style of pbrt-v4's interval tests: for each
// operation, IRT_PROPERTY_TRIALS (default 10⁶) seeded trials with adversarial operands
// (many decades, straddling 0, degenerate, exact halves, tiny and huge widths). Points are
// drawn inside the operands, the exact result is computed in long double (64-bit mantissa,
// 11 bits more than the double bounds), and it must lie inside the result interval.
#include <gtest/gtest.h>

#include "interval_test_util.h"
#include "property_util.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include "interval/interval.h"
#include "util/error.h"

namespace irt {
namespace {

using LD = long double;
constexpr double kInf = std::numeric_limits<double>::infinity();

using testing::containsLD;
using testing::FailureLog;
using testing::propertyTrials;
using testing::Rng;
using testing::wardExact;

/// A double over many decades, or a special kind: exact halves, 0, values near 1.
double randomValue(Rng& rng) {
    auto unit = [](Rng& r) { return r.unit(); };
    const double sign = (rng() & 1) ? -1.0 : 1.0;
    switch (rng() % 8) {
        case 0:
        case 1:
        case 2:
            return sign * std::ldexp(1.0 + unit(rng), static_cast<int>(rng() % 121) - 60);
        case 3:
            return static_cast<double>(static_cast<int>(rng() % 41) - 20) / 2.0;
        case 4:
            return sign * unit(rng);
        case 5:
            return sign * std::ldexp(1.0 + unit(rng), static_cast<int>(rng() % 2000) - 1000);
        case 6:
            return 0.0;
        default:
            return sign * (1.0 + std::ldexp(unit(rng) - 0.5, -static_cast<int>(rng() % 52)));
    }
}

Interval randomInterval(Rng& rng) {
    const double a = randomValue(rng);
    switch (rng() % 6) {
        case 0:
            return Interval(a, randomValue(rng));
        case 1:
            return Interval(a);
        case 2:
            return Interval(-std::abs(a), std::abs(randomValue(rng)));
        case 3: {
            double b = a;
            for (int k = static_cast<int>(rng() % 5); k > 0; --k) b = nextUp(b);
            return Interval(a, b);
        }
        case 4:
            return Interval(-std::ldexp(1.0, static_cast<int>(rng() % 1000)),
                            std::ldexp(1.0, static_cast<int>(rng() % 1000)));
        default:
            return Interval(static_cast<int>(rng() % 21) / 2.0,
                            static_cast<int>(rng() % 21) / 2.0 - 5.0);
    }
}

/// A real number inside i (as a long double): an end, the midpoint, or anywhere between.
LD randomPoint(const Interval& i, Rng& rng) {
    const LD lo = i.lower(), hi = i.upper();
    switch (rng() % 4) {
        case 0:
            return lo;
        case 1:
            return hi;
        case 2:
            return i.midpoint();
        default: {
            const LD u = rng.unit();
            return std::clamp(lo + u * (hi - lo), lo, hi);
        }
    }
}

std::string describe(const Interval& a, const Interval* b, LD x, LD y, LD exact,
                     const Interval& r) {
    std::ostringstream os;
    os.precision(21);
    os << "a=" << a;
    if (b)
        os << " b=" << *b;
    os << " x=" << x;
    if (b)
        os << " y=" << y;
    os << " exact=" << exact << " result=" << r;
    return os.str();
}

using BinaryInterval = std::function<Interval(const Interval&, const Interval&)>;
using BinaryExact = std::function<LD(LD, LD)>;

void checkBinary(std::uint64_t seed, const BinaryInterval& op, const BinaryExact& exact,
                 bool divides) {
    Rng rng(seed);
    FailureLog log;
    const int trials = propertyTrials();
    for (int t = 0; t < trials; ++t) {
        const Interval a = randomInterval(rng), b = randomInterval(rng);
        const Interval r = op(a, b);
        if (!(r.lower() <= r.upper()))
            log.fail("unordered result " + describe(a, &b, 0, 0, 0, r));
        if (divides && b.containsZero()) {
            if (r.isBounded())
                log.fail("bounded quotient by 0 " + describe(a, &b, 0, 0, 0, r));
            continue;
        }
        for (int p = 0; p < 3; ++p) {
            const LD x = randomPoint(a, rng), y = randomPoint(b, rng);
            const LD e = exact(x, y);
            if (!containsLD(r, e))
                log.fail(describe(a, &b, x, y, e, r));
        }
    }
    EXPECT_EQ(log.failures, 0) << log.first;
}

void checkUnary(std::uint64_t seed, const std::function<Interval(const Interval&)>& op,
                const std::function<LD(LD)>& exact, const std::function<bool(LD)>& inDomain,
                const std::function<Interval(Rng&)>& operand) {
    Rng rng(seed);
    FailureLog log;
    const int trials = propertyTrials();
    for (int t = 0; t < trials; ++t) {
        const Interval a = operand(rng);
        const Interval r = op(a);
        if (!(r.lower() <= r.upper()))
            log.fail("unordered result " + describe(a, nullptr, 0, 0, 0, r));
        for (int p = 0; p < 3; ++p) {
            const LD x = randomPoint(a, rng);
            if (!inDomain(x))
                continue;
            const LD e = exact(x);
            if (!containsLD(r, e))
                log.fail(describe(a, nullptr, x, 0, e, r));
        }
    }
    EXPECT_EQ(log.failures, 0) << log.first;
}

TEST(IntervalTest, NextUpDownMatchNextafter) {
    Rng rng(1);
    const double specials[] = {0.0,
                               -0.0,
                               std::numeric_limits<double>::denorm_min(),
                               -std::numeric_limits<double>::denorm_min(),
                               std::numeric_limits<double>::min(),
                               std::numeric_limits<double>::max(),
                               -std::numeric_limits<double>::max(),
                               kInf,
                               -kInf,
                               1.0,
                               -1.0};
    for (double v : specials) {
        EXPECT_EQ(nextUp(v), std::nextafter(v, kInf)) << v;
        EXPECT_EQ(nextDown(v), std::nextafter(v, -kInf)) << v;
    }
    for (int t = 0; t < 100000; ++t) {
        const double v = randomValue(rng);
        ASSERT_EQ(nextUp(v), std::nextafter(v, kInf)) << v;
        ASSERT_EQ(nextDown(v), std::nextafter(v, -kInf)) << v;
    }
    EXPECT_TRUE(std::isnan(nextUp(std::nan(""))));
    EXPECT_TRUE(std::isnan(nextDown(std::nan(""))));
}

TEST(IntervalTest, ConstructionOrdersBoundsAndRejectsNaN) {
    const Interval a(3.0, -2.0);
    EXPECT_EQ(a.lower(), -2.0);
    EXPECT_EQ(a.upper(), 3.0);
    EXPECT_FALSE(Interval(std::nan(""), 1.0).isBounded());
    EXPECT_TRUE(Interval(std::nan(""), 1.0).contains(Interval(-1e300, 1e300)));
    EXPECT_FALSE(Interval(std::nan("")).isBounded());
    EXPECT_TRUE(Interval(2.0).isPoint());
    EXPECT_EQ(Interval().lower(), 0.0);
    EXPECT_EQ(Interval().upper(), 0.0);
}

TEST(IntervalTest, Predicates) {
    const Interval a(-1.0, 2.0);
    EXPECT_TRUE(a.contains(0.0));
    EXPECT_TRUE(a.containsZero());
    EXPECT_FALSE(a.contains(2.5));
    EXPECT_TRUE(a.contains(Interval(-1.0, 2.0)));
    EXPECT_FALSE(a.contains(Interval(-1.5, 0.0)));
    EXPECT_TRUE(Interval(1.0, 2.0).isAbove(0.5));
    EXPECT_FALSE(Interval(1.0, 2.0).isAbove(1.0));
    EXPECT_TRUE(Interval(1.0, 2.0).isBelow(2.5));
    EXPECT_EQ(a.magnitude(), 2.0);
    EXPECT_EQ(Interval(-7.0, 2.0).magnitude(), 7.0);
    EXPECT_FALSE(Interval::entire().isBounded());
    EXPECT_FALSE(Interval(0.0, kInf).isBounded());
}

TEST(IntervalTest, WidthIsAnUpperBoundAndMidpointIsInside) {
    Rng rng(2);
    for (int t = 0; t < 200000; ++t) {
        const Interval a = randomInterval(rng);
        ASSERT_GE(static_cast<LD>(a.width()),
                  static_cast<LD>(a.upper()) - static_cast<LD>(a.lower()))
            << a;
        ASSERT_TRUE(a.contains(a.midpoint())) << a;
    }
    EXPECT_EQ(Interval(3.0).width(), 0.0);
    EXPECT_EQ(Interval(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max())
                  .midpoint(),
              0.0);
    EXPECT_EQ(Interval::entire().midpoint(), 0.0);
    EXPECT_EQ(Interval(2.0, kInf).midpoint(), 2.0);
    EXPECT_EQ(Interval(-kInf, -3.0).midpoint(), -3.0);
    const double tiny = std::numeric_limits<double>::denorm_min();
    EXPECT_EQ(Interval(tiny).midpoint(), tiny);
}

TEST(IntervalTest, DegenerateOperandsGiveOneUlpEachSide) {
    Rng rng(3);
    for (int t = 0; t < 100000; ++t) {
        const double a = randomValue(rng), b = randomValue(rng);
        const Interval s = Interval(a) + Interval(b);
        const bool exact = a == 0.0 || b == 0.0 || a + b == 0.0;
        ASSERT_EQ(s.lower(), exact ? a + b : nextDown(a + b));
        ASSERT_EQ(s.upper(), exact ? a + b : nextUp(a + b));
        const Interval p = Interval(a) * Interval(b);
        if (std::isfinite(a * b) && a * b != 0.0) {
            ASSERT_EQ(p.lower(), nextDown(a * b));
            ASSERT_EQ(p.upper(), nextUp(a * b));
        }
        const Interval e = exp(Interval(a));
        if (std::isfinite(e.upper()) && e.lower() > std::numeric_limits<double>::min()) {
            ASSERT_EQ(e.upper(), nextUp(nextUp(std::exp(a))));
            ASSERT_EQ(e.lower(), nextDown(nextDown(std::exp(a))));
        }
    }
}

TEST(IntervalTest, ExactZerosStayExact) {
    // Adding or multiplying by an exact 0 needs no widening; neither does exact cancellation.
    const Interval a(1.25, 3.5);
    EXPECT_EQ(a + Interval(), a);
    EXPECT_EQ(a - Interval(), a);
    EXPECT_EQ(a * Interval(), Interval());
    EXPECT_EQ(a * 0.0, Interval());
    EXPECT_EQ(Interval(2.0) - Interval(2.0), Interval());
    EXPECT_EQ(addRoundUp(0.0, 0.75), 0.75);
    EXPECT_EQ(mulRoundUp(0.0, 0.75), 0.0);
    EXPECT_EQ(mulRoundUp(3.0, 0.75), nextUp(2.25));
    EXPECT_FALSE((Interval::entire() * Interval()).isBounded());
}

TEST(IntervalTest, AdditionContainsExact) {
    checkBinary(
        10, [](const Interval& a, const Interval& b) { return a + b; },
        [](LD x, LD y) { return x + y; }, false);
}

TEST(IntervalTest, SubtractionContainsExact) {
    checkBinary(
        11, [](const Interval& a, const Interval& b) { return a - b; },
        [](LD x, LD y) { return x - y; }, false);
}

TEST(IntervalTest, MultiplicationContainsExact) {
    checkBinary(
        12, [](const Interval& a, const Interval& b) { return a * b; },
        [](LD x, LD y) { return x * y; }, false);
}

TEST(IntervalTest, DivisionContainsExactAndIsUnboundedByZero) {
    checkBinary(
        13, [](const Interval& a, const Interval& b) { return a / b; },
        [](LD x, LD y) { return x / y; }, true);
}

TEST(IntervalTest, MixedScalarOperationsContainExact) {
    Rng rng(14);
    FailureLog log;
    for (int t = 0; t < propertyTrials(); ++t) {
        const Interval a = randomInterval(rng);
        const double s = randomValue(rng);
        const LD x = randomPoint(a, rng);
        if (!containsLD(a + s, x + s))
            log.fail("a+s " + describe(a, nullptr, x, s, x + s, a + s));
        if (!containsLD(s - a, s - x))
            log.fail("s-a " + describe(a, nullptr, x, s, s - x, s - a));
        if (!containsLD(a - s, x - s))
            log.fail("a-s " + describe(a, nullptr, x, s, x - s, a - s));
        if (!containsLD(a * s, x * s))
            log.fail("a*s " + describe(a, nullptr, x, s, x * s, a * s));
        if (s != 0.0 && !containsLD(a / s, x / s))
            log.fail("a/s " + describe(a, nullptr, x, s, x / s, a / s));
        if (s == 0.0 && (a / s).isBounded())
            log.fail("a/0 bounded");
    }
    EXPECT_EQ(log.failures, 0) << log.first;
}

TEST(IntervalTest, NegationIsExact) {
    const Interval a(-1.5, 4.0);
    EXPECT_EQ((-a).lower(), -4.0);
    EXPECT_EQ((-a).upper(), 1.5);
}

TEST(IntervalTest, SquareContainsExactAndIsTighterThanProduct) {
    checkUnary(
        20, [](const Interval& a) { return sqr(a); }, [](LD x) { return x * x; },
        [](LD) { return true; }, randomInterval);
    const Interval s = sqr(Interval(-2.0, 3.0));
    EXPECT_EQ(s.lower(), 0.0);
    EXPECT_LE(s.upper(), nextUp(9.0));
    EXPECT_LT((Interval(-2.0, 3.0) * Interval(-2.0, 3.0)).lower(), -5.0);
}

TEST(IntervalTest, SqrtContainsExactOnTheNonNegativePart) {
    checkUnary(
        21, [](const Interval& a) { return sqrt(a); }, [](LD x) { return std::sqrt(x); },
        [](LD x) { return x >= 0; }, randomInterval);
    EXPECT_EQ(sqrt(Interval(-4.0, 4.0)).lower(), 0.0);
    EXPECT_FALSE(sqrt(Interval(-4.0, -1.0)).isBounded());
}

TEST(IntervalTest, ExpContainsExact) {
    // Exponents over the whole useful range and beyond (overflow and underflow).
    auto operand = [](Rng& rng) {
        const Interval a = randomInterval(rng);
        if (rng() % 2)
            return a;
        const double scale = std::ldexp(1.0, static_cast<int>(rng() % 10));  // up to 512
        return Interval(std::tanh(a.lower()) * scale, std::tanh(a.upper()) * scale * 1.5);
    };
    checkUnary(
        22, [](const Interval& a) { return exp(a); }, [](LD x) { return std::exp(x); },
        [](LD) { return true; }, operand);
}

TEST(IntervalTest, ReciprocalContainsExactAndIsUnboundedAtZero) {
    checkUnary(
        23, [](const Interval& a) { return reciprocal(a); }, [](LD x) { return 1 / x; },
        [](LD x) { return x != 0; },
        [](Rng& rng) {
            Interval a = randomInterval(rng);
            while (a.containsZero()) a = randomInterval(rng);
            return a;
        });
    EXPECT_FALSE(reciprocal(Interval(-1.0, 1.0)).isBounded());
    EXPECT_FALSE(reciprocal(Interval(0.0, 1.0)).isBounded());
    EXPECT_FALSE((Interval(1.0) / Interval(0.0, 2.0)).isBounded());
}

TEST(IntervalTest, UnboundedOperandsNeverGiveNaN) {
    const Interval whole = Interval::entire();
    const Interval zero;
    const Interval halfLine(0.0, kInf);
    for (const Interval& r : {whole * zero, halfLine * zero, whole + (-whole), halfLine / halfLine,
                              Interval(kInf) - Interval(kInf), exp(whole), sqrt(whole)}) {
        EXPECT_FALSE(std::isnan(r.lower()));
        EXPECT_FALSE(std::isnan(r.upper()));
        EXPECT_LE(r.lower(), r.upper());
    }
    EXPECT_FALSE((whole * zero).isBounded());
}

TEST(IntervalTest, AbsMinMaxHullIntersect) {
    const Interval a(-3.0, 1.0), b(0.5, 4.0);
    EXPECT_EQ(abs(a), Interval(0.0, 3.0));
    EXPECT_EQ(abs(Interval(-3.0, -1.0)), Interval(1.0, 3.0));
    EXPECT_EQ(abs(b), b);
    EXPECT_EQ(min(a, b), Interval(-3.0, 1.0));
    EXPECT_EQ(max(a, b), Interval(0.5, 4.0));
    EXPECT_EQ(hull(a, b), Interval(-3.0, 4.0));
    ASSERT_TRUE(intersect(a, b).has_value());
    EXPECT_EQ(*intersect(a, b), Interval(0.5, 1.0));
    EXPECT_FALSE(intersect(Interval(0.0, 1.0), Interval(2.0, 3.0)).has_value());
    EXPECT_EQ(Interval::rangeOfSquare(3.0).lower(), 0.0);
    EXPECT_GE(Interval::rangeOfSquare(3.0).upper(), 9.0);
    EXPECT_GE(static_cast<LD>(Interval::rangeOfProduct(0.1, 0.3).upper()),
              static_cast<LD>(0.1) * static_cast<LD>(0.3));

    Rng rng(30);
    FailureLog log;
    for (int t = 0; t < 100000; ++t) {
        const Interval x = randomInterval(rng), y = randomInterval(rng);
        const LD px = randomPoint(x, rng), py = randomPoint(y, rng);
        if (!containsLD(abs(x), std::abs(px)))
            log.fail("abs " + describe(x, nullptr, px, 0, 0, abs(x)));
        if (!containsLD(min(x, y), std::min(px, py)))
            log.fail("min");
        if (!containsLD(max(x, y), std::max(px, py)))
            log.fail("max");
        if (!hull(x, y).contains(x) || !hull(x, y).contains(y))
            log.fail("hull");
        const double d = std::abs(randomValue(rng)), e = std::abs(randomValue(rng));
        if (!containsLD(Interval::rangeOfProduct(d, e), static_cast<LD>(d) * e))
            log.fail("product");
        if (!containsLD(Interval::rangeOfSquare(d), static_cast<LD>(d) * d))
            log.fail("square");
    }
    EXPECT_EQ(log.failures, 0) << log.first;
}

LD wardSecondExact(LD u, LD sigma) {
    const LD s2 = sigma * sigma;
    return wardExact(u, sigma) * (4 / (s2 * s2 * std::pow(u, 6)) - 6 / (s2 * std::pow(u, 4)));
}

double randomSigma(Rng& rng) {
    return 0.02 * std::exp(-std::log(0.02) * rng.unit());
}

/// A sub-range of (0, 1.2], often near 1 and often tiny in width.
Interval randomCosineRange(Rng& rng) {
    auto unit = [](Rng& r) { return r.unit(); };
    const double c = rng() % 3 == 0 ? 1.0 - std::ldexp(unit(rng), -static_cast<int>(rng() % 40))
                                    : 0.02 + 1.1 * unit(rng);
    const double w = std::ldexp(unit(rng), -static_cast<int>(rng() % 30));
    return Interval(std::max(1e-3, c - w), c + w * unit(rng));
}

TEST(IntervalTest, WardExponentialContainsExact) {
    Rng rng(40);
    FailureLog log;
    for (int t = 0; t < propertyTrials(); ++t) {
        const double sigma = randomSigma(rng);
        const Interval u = randomCosineRange(rng);
        const Interval w = wardExponential(u, sigma);
        const LD x = randomPoint(u, rng);
        if (!containsLD(w, wardExact(x, sigma)))
            log.fail(describe(u, nullptr, x, sigma, wardExact(x, sigma), w));
    }
    EXPECT_EQ(log.failures, 0) << log.first;
    EXPECT_THROW(wardExponential(Interval(0.5), 0.0), Error);
    EXPECT_THROW(wardExponential(Interval(0.5), std::nan("")), Error);
}

TEST(IntervalTest, WardSecondDerivativeRangeContainsEverySample) {
    // w'' is not monotone; its range over the interval must hold w'' at dense samples and
    // at its true critical points, which the sampling might skip.
    Rng rng(41);
    FailureLog log;
    long tighterThanNaive = 0;
    const int trials = std::max(1, propertyTrials() / 10);
    for (int t = 0; t < trials; ++t) {
        const double sigma = randomSigma(rng);
        const Interval u = randomCosineRange(rng);
        const Interval bound = wardSecondDerivativeRange(u, sigma);
        const LD lo = u.lower(), hi = u.upper();
        for (int k = 0; k <= 16; ++k) {
            const LD x = lo + (hi - lo) * k / 16;
            if (!containsLD(bound, wardSecondExact(x, sigma)))
                log.fail(describe(u, nullptr, x, sigma, wardSecondExact(x, sigma), bound));
        }
        for (LD s : {(9 - std::sqrt(33.0L)) / 12, (9 + std::sqrt(33.0L)) / 12}) {
            const LD x = std::sqrt(s) / sigma;
            if (lo <= x && x <= hi && !containsLD(bound, wardSecondExact(x, sigma)))
                log.fail("critical " +
                         describe(u, nullptr, x, sigma, wardSecondExact(x, sigma), bound));
        }
        if (bound.width() <= wardSecondDerivative(u, sigma).width())
            ++tighterThanNaive;
    }
    EXPECT_EQ(log.failures, 0) << log.first;
    EXPECT_GT(tighterThanNaive, trials * 9 / 10);
}

}  // namespace
}  // namespace irt
