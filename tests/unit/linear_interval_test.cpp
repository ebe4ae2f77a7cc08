// SPDX-License-Identifier: MIT
//
// Property tests for irt::LinearInterval (SPEC 4.2). A linear interval F = K + Σ M_i x_i
// promises: for every x in the domain, f(x) = k + Σ m_i x_i for some k ∈ K, m_i ∈ M_i that
// may depend on x. So the most adversarial function F admits picks new k and m_i at every
// point; the per-operation tests do exactly that (IRT_PROPERTY_TRIALS, default 10⁶, seeded
// trials per operation), apply the operation to the chosen values in long double, and check
// the result lies in H.evaluate(x) and in H.range(). Composition tests build random
// nonlinear expressions from the variables, compare them with the same expression evaluated
// in long double at random points, and check that errorBound() bounds the real error of
// quadrilinear interpolation from the 16 corner samples.
#include <gtest/gtest.h>

#include "property_util.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "interval/linear_interval.h"
#include "util/error.h"

namespace irt {
namespace {

using LD = long double;
using LI = LinearInterval;
using Point = std::array<double, 4>;
constexpr int kN = 4;

using testing::propertyTrials;
using testing::Rng;

double uniform(Rng& rng, double lo, double hi) {
    return lo + (hi - lo) * rng.unit();
}
double logUniform(Rng& rng, double lo, double hi) {
    return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

bool containsLD(const Interval& i, LD v) {
    return static_cast<LD>(i.lower()) <= v && v <= static_cast<LD>(i.upper());
}

/// Half-widths over many decades, sometimes exactly 0 or an exact eighth.
LinearDomain randomDomain(Rng& rng, double lo = 1e-6, double hi = 1.0) {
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
Point randomPoint(const LinearDomain& dom, Rng& rng) {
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

struct FailureLog {
    long failures = 0;
    std::string first;
    void fail(const std::string& what) {
        if (failures++ == 0)
            first = what;
    }
};

std::string describe(const LI& f) {
    std::ostringstream os;
    os << "K=" << f.constantTerm();
    for (int i = 0; i < kN; ++i)
        os << " M" << i << "=" << f.coefficient(i) << "(D=" << f.domain().delta(i) << ")";
    return os.str();
}

std::string describePoint(const Point& x, LD exact, const LI& h) {
    std::ostringstream os;
    os.precision(21);
    os << "x=(" << x[0] << "," << x[1] << "," << x[2] << "," << x[3] << ") exact=" << exact
       << " H(x)=" << h.evaluate(x) << " range=" << h.range() << " H: " << describe(h);
    return os.str();
}

/// Context is a callable giving the message prefix, built only on failure.
template <typename Context>
void checkContains(const LI& h, const Point& x, LD exact, FailureLog& log, Context&& context) {
    if (!containsLD(h.evaluate(x), exact) || !containsLD(h.range(), exact))
        log.fail(std::string(context()) + " " + describePoint(x, exact, h));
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

LD wardExact(LD u, LD sigma) {
    return std::exp((1 - 1 / (u * u)) / (sigma * sigma));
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
