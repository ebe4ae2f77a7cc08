// SPDX-License-Identifier: MIT
//
// Composition and error-bound tests for irt::LinearInterval (SPEC 4.2). Random nonlinear
// expressions built from the variables are compared with the same expression evaluated in
// long double at random points, which must lie in H.evaluate(x) and in H.range(), and
// errorBound() must bound the real error of quadrilinear interpolation from the 16 corner
// samples. Then the bound on small cases worked by hand (x², x0·x1, the Taylor reciprocal),
// the flagging of unbounded results, and linear against constant intervals over shrinking
// cells. The per-operation tests are in linear_interval_test.cpp.
#include <gtest/gtest.h>

#include "interval_test_util.h"
#include "property_util.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "interval/linear_interval.h"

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

// Random nonlinear expressions, evaluated with linear intervals and in long double.
enum class Op { Add, Sub, Mul, Sqr, Scale, Recip, RecipTaylor, Sqrt, Rsqrt, Exp, Ward, Div };

struct Node {
    Op op;
    int a = 0, b = 0;
    double p = 0.0, q = 0.0;
};

struct Expression {
    std::array<double, kN> scale, offset;  ///< leaf i is scale_i·x_i + offset_i
    std::vector<Node> nodes;               ///< each refers to earlier values (leaves first)
};

Expression randomExpression(Rng& rng) {
    Expression e;
    for (int i = 0; i < kN; ++i) {
        e.scale[i] = uniform(rng, -2.0, 2.0);
        e.offset[i] = uniform(rng, -1.0, 1.0);
    }
    const int count = 2 + static_cast<int>(rng() % 6);
    for (int n = 0; n < count; ++n) {
        const int values = kN + n;
        Node node;
        node.op = static_cast<Op>(rng() % 12);
        node.a = static_cast<int>(rng() % values);
        node.b = static_cast<int>(rng() % values);
        node.p = uniform(rng, -1.5, 1.5);
        node.q = uniform(rng, 0.2, 2.0);
        if (node.op == Op::Ward)
            node.p = logUniform(rng, 0.05, 1.0);
        e.nodes.push_back(node);
    }
    return e;
}

/// The same expression in both arithmetics; the shifted forms keep arguments in domain.
template <typename T, typename Var, typename Lift>
T evaluateExpression(const Expression& e, Var var, Lift lift) {
    std::vector<T> v;
    for (int i = 0; i < kN; ++i) v.push_back(var(i) * e.scale[i] + e.offset[i]);
    for (const Node& n : e.nodes) {
        const T& a = v[n.a];
        const T& b = v[n.b];
        switch (n.op) {
            case Op::Add:
                v.push_back(a + b);
                break;
            case Op::Sub:
                v.push_back(a - b);
                break;
            case Op::Mul:
                v.push_back(a * b);
                break;
            case Op::Sqr:
                v.push_back(lift.sqr(a));
                break;
            case Op::Scale:
                v.push_back(a * n.p + n.q);
                break;
            case Op::Recip:
                v.push_back(lift.reciprocal(a));
                break;
            case Op::RecipTaylor:
                v.push_back(lift.reciprocalTaylor(lift.sqr(a) + n.q));
                break;
            case Op::Sqrt:
                v.push_back(lift.sqrt(lift.sqr(a) + n.q));
                break;
            case Op::Rsqrt:
                v.push_back(lift.rsqrt(lift.sqr(a) + n.q));
                break;
            case Op::Exp:
                v.push_back(lift.exp(a * n.p));
                break;
            case Op::Ward:
                v.push_back(lift.ward(lift.rsqrt(lift.sqr(a) + 1.0), n.p));
                break;
            case Op::Div:
                v.push_back(a / (lift.sqr(b) + n.q));
                break;
        }
    }
    return v.back();
}

struct LinearLift {
    LI sqr(const LI& a) const { return irt::sqr(a); }
    LI reciprocal(const LI& a) const { return irt::reciprocal(a); }
    LI reciprocalTaylor(const LI& a) const { return irt::reciprocalTaylor(a); }
    LI sqrt(const LI& a) const { return irt::sqrt(a); }
    LI rsqrt(const LI& a) const { return irt::rsqrt(a); }
    LI exp(const LI& a) const { return irt::exp(a); }
    LI ward(const LI& a, double sigma) const { return irt::wardExponential(a, sigma); }
};

struct ExactLift {
    LD sqr(LD a) const { return a * a; }
    LD reciprocal(LD a) const { return 1 / a; }
    LD reciprocalTaylor(LD a) const { return 1 / a; }
    LD sqrt(LD a) const { return std::sqrt(a); }
    LD rsqrt(LD a) const { return 1 / std::sqrt(a); }
    LD exp(LD a) const { return std::exp(a); }
    LD ward(LD a, double sigma) const { return wardExact(a, sigma); }
};

LI linearOf(const Expression& e, const LinearDomain& dom) {
    return evaluateExpression<LI>(
        e, [&dom](int i) { return LI::variable(dom, i); }, LinearLift{});
}

LD exactOf(const Expression& e, const Point& x) {
    return evaluateExpression<LD>(
        e, [&x](int i) { return static_cast<LD>(x[i]); }, ExactLift{});
}

TEST(LinearIntervalTest, CompositionsContainTheExactFunction) {
    Rng rng(200);
    FailureLog log;
    long bounded = 0;
    const int trials = std::max(1, propertyTrials() / 5);
    for (int t = 0; t < trials; ++t) {
        const Expression e = randomExpression(rng);
        const LinearDomain dom = randomDomain(rng, 1e-5, 0.3);
        const LI f = linearOf(e, dom);
        if (!f.isBounded())
            continue;
        ++bounded;
        for (int p = 0; p < 4; ++p) {
            const Point x = randomPoint(dom, rng);
            checkContains(f, x, exactOf(e, x), log,
                          [&] { return "composition " + std::to_string(t) + " " + describe(f); });
        }
    }
    EXPECT_EQ(log.failures, 0) << log.first;
    EXPECT_GT(bounded, trials * 3 / 4);
}

/// Quadrilinear interpolation from the 16 corners (x_i = ±Δ_i) at x.
LD interpolateCorners(const std::array<LD, 16>& corner, const LinearDomain& dom, const Point& x) {
    LD sum = 0;
    for (int c = 0; c < 16; ++c) {
        LD w = 1;
        for (int i = 0; i < kN; ++i) {
            const LD t = dom.delta(i) > 0.0 ? static_cast<LD>(x[i]) / dom.delta(i) : 0;
            w *= (c >> i & 1) ? (1 + t) / 2 : (1 - t) / 2;
        }
        sum += w * corner[c];
    }
    return sum;
}

TEST(LinearIntervalTest, ErrorBoundCoversQuadrilinearInterpolation) {
    Rng rng(300);
    FailureLog log;
    long bounded = 0;
    double worstRatio = 0.0;
    const int trials = std::max(1, propertyTrials() / 20);
    for (int t = 0; t < trials; ++t) {
        const Expression e = randomExpression(rng);
        const LinearDomain dom = randomDomain(rng, 1e-5, 0.3);
        const LI f = linearOf(e, dom);
        const double bound = f.errorBound();
        if (!std::isfinite(bound))
            continue;
        ++bounded;
        double axisSum = f.constantTerm().width();
        for (int i = 0; i < kN; ++i) axisSum += f.axisError(i);
        if (axisSum > bound)
            log.fail("axis errors exceed the bound");
        std::array<LD, 16> corner;
        LD scale = 0;
        for (int c = 0; c < 16; ++c) {
            Point xc;
            for (int i = 0; i < kN; ++i) xc[i] = (c >> i & 1) ? dom.delta(i) : -dom.delta(i);
            corner[c] = exactOf(e, xc);
            scale = std::max(scale, std::abs(corner[c]));
        }
        for (int p = 0; p < 8; ++p) {
            Point x;
            for (int i = 0; i < kN; ++i) x[i] = uniform(rng, -1.0, 1.0) * dom.delta(i);
            if (p == 0)
                x = {0.0, 0.0, 0.0, 0.0};
            const LD error = std::abs(exactOf(e, x) - interpolateCorners(corner, dom, x));
            if (error > bound + 64 * std::numeric_limits<LD>::epsilon() * scale) {
                std::ostringstream os;
                os.precision(17);
                os << "expression " << t << ": error " << static_cast<double>(error) << " > bound "
                   << bound << " " << describe(f);
                log.fail(os.str());
            }
            // Tightness, where the bound stands well above the long double rounding noise.
            if (bound > 1e-9 * static_cast<double>(scale))
                worstRatio = std::max(worstRatio, static_cast<double>(error / bound));
        }
    }
    EXPECT_EQ(log.failures, 0) << log.first;
    EXPECT_GT(bounded, trials * 3 / 4);
    EXPECT_LE(worstRatio, 1.0 + 1e-9);
    RecordProperty("worst_error_over_bound", std::to_string(worstRatio));
}

TEST(LinearIntervalTest, SquareOfAVariableIsBoundedTightly) {
    // x² over [−Δ, Δ]: linear interpolation from the ends is off by exactly Δ² at 0, and the
    // linear interval bound is Δ² up to rounding.
    const double d = 0.3;
    const LinearDomain dom({d, 0.0, 0.0, 0.0});
    const LI f = sqr(LI::variable(dom, 0));
    EXPECT_GE(f.errorBound(), d * d);
    EXPECT_LE(f.errorBound(), d * d * (1.0 + 1e-14));
    // The product of two variables: the bound is 2·Δ0Δ1 from the cross term.
    const LinearDomain dom2({0.5, 0.25, 0.0, 0.0});
    const LI g = LI::variable(dom2, 0) * LI::variable(dom2, 1);
    EXPECT_NEAR(g.errorBound(), 2 * 0.5 * 0.25, 1e-14);
    EXPECT_EQ(g.axisError(0), 0.0);
}

TEST(LinearIntervalTest, TaylorReciprocalIsTighterThanFirstOrder) {
    const LinearDomain dom({1.0, 0.0, 0.0, 0.0});
    const LI f = LI::variable(dom, 0) * 0.1 + 1.0;  // 1 + 0.1x on [−1, 1]
    const double first = reciprocal(f).errorBound(), second = reciprocalTaylor(f).errorBound();
    // The real error of the chord at 0 is (1/0.9 + 1/1.1)/2 − 1 ≈ 0.0101.
    EXPECT_GT(second, 0.0101);
    EXPECT_LT(second, first);
    EXPECT_NEAR(first, 0.0202, 1e-3);
    EXPECT_NEAR(second, 0.0137, 1e-3);
}

TEST(LinearIntervalTest, UnboundedResultsAreFlagged) {
    const LinearDomain dom({1.0, 0.0, 0.0, 0.0});
    const LI x = LI::variable(dom, 0);  // range [−1, 1]
    EXPECT_FALSE(reciprocal(x).isBounded());
    EXPECT_FALSE(reciprocalTaylor(x).isBounded());
    EXPECT_FALSE(sqrt(x + 1.0).isBounded());  // reaches 0
    EXPECT_TRUE(sqrt(x + 1.5).isBounded());
    EXPECT_FALSE(rsqrt(x).isBounded());
    EXPECT_FALSE(wardExponential(x, 0.2).isBounded());
    EXPECT_FALSE(exp(x * 1e6).isBounded());  // overflows
    EXPECT_FALSE((x / x).isBounded());
    EXPECT_FALSE((LI::unbounded(dom) * x).isBounded());
    EXPECT_FALSE((x * Interval::entire()).isBounded());
    EXPECT_EQ((x * Interval::entire()).errorBound(), std::numeric_limits<double>::infinity());
}

TEST(LinearIntervalTest, LinearIntervalsBeatConstantIntervals) {
    // The comparison of the paper's Fig. 16: one expression bounded both ways over a cell.
    // A Ward highlight seen along a normalised direction, plus a smooth term. The constant
    // bound shrinks linearly with the cell, the linear interval bound quadratically.
    const auto shading = [](auto a, auto b, auto c, auto d) {
        const auto ix = c - a + 0.3, iy = d - b - 0.2;
        const auto invLength = rsqrt(sqr(ix) + sqr(iy) + 4.0);
        return wardExponential(invLength * 2.0, 0.15) * 0.5 + exp(ix * 0.5) * 0.25;
    };
    const auto at = [&](double d) { return compareBounds(LinearDomain({d, d, d, d}), shading); };
    const BoundComparison big = at(0.01), small = at(0.005);
    EXPECT_LT(big.linearInterval * 4.0, big.constantInterval);
    EXPECT_NEAR(big.constantInterval / small.constantInterval, 2.0, 0.2);
    EXPECT_NEAR(big.linearInterval / small.linearInterval, 4.0, 1.0);
    const LinearDomain dom({0.05, 0.05, 0.05, 0.05});
    const BoundComparison ex = compareBounds(dom, [](auto a, auto, auto, auto) { return exp(a); });
    EXPECT_NEAR(ex.constantInterval, std::exp(0.05) - std::exp(-0.05), 1e-12);
    EXPECT_LT(ex.linearInterval, 0.1 * ex.constantInterval);
}

}  // namespace
}  // namespace irt
