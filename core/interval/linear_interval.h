// SPDX-License-Identifier: MIT
//
// Linear interval arithmetic (Hansen 1975), SPEC 4.2: how radiance over a linetree cell is
// bounded. Over a cell the four ray coordinates are centred, x = (a,b,c,d) − centre, with
// x_i ∈ [−Δ_i, Δ_i] (a LinearDomain). A LinearInterval F = K + Σ_i M_i·x_i, with K and the
// M_i Intervals, encloses a function f of x in this sense:
//
//   for every x in the domain there are k ∈ K and m_i ∈ M_i (which may depend on x)
//   with f(x) = k + Σ_i m_i·x_i.
//
// Every operation below keeps that statement true, with outward rounding (interval.h); the
// comment on each gives the argument. From it follow the range of f over the cell (range())
// and the bound on quadrilinear interpolation of exact samples (errorBound()):
//   |f(x) − f̃(x)| ≤ e = width(K) + Σ_i width(M_i)·Δ_i.
// Proof: f̃(x) = Σ_c w_c(x)·f(x_c) over the 2^N corners, w_c ≥ 0, Σ w_c = 1 and
// Σ_c w_c x_c = x (multilinear interpolation reproduces affine functions). Writing
// f(x_c) = k_c + Σ m_ci x_ci and m_i = mid(M_i) + δ_i with |δ_i| ≤ width(M_i)/2,
//   f(x) − f̃(x) = (k − Σ w_c k_c) + Σ_i [(m_i − mid M_i)x_i − Σ_c w_c (m_ci − mid M_i) x_ci],
// and each bracket is at most width(M_i)·Δ_i in size. The per-axis terms width(M_i)·Δ_i
// (axisError) tell the four-way split which axes carry the error.
//
// Results that cannot be bounded (a reciprocal of a function whose range holds 0, a square
// root of one that may reach 0, an overflow) come back unbounded: isBounded() is false, the
// range is the whole line and errorBound() is infinite, so such a cell is simply invalid.
//
// Everything is inline and allocation-free: it runs per linetree cell. The domain is stored
// by value (N doubles), so a LinearInterval cannot outlive it; the operands of a binary
// operation must share it (asserted).
//
// The same expressions evaluated with plain Intervals over the whole cell give the
// constant-interval bound width(range) that the paper compares against (its Fig. 16):
// compareBounds() evaluates one generic expression both ways.
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <tuple>
#include <utility>

#include "interval/interval.h"
#include "util/error.h"

namespace irt {

/// The cell's half-widths: x_i ∈ [−Δ_i, Δ_i].
template <int N>
class LinearDomainN {
public:
    /// Throws Error unless every Δ_i is finite and ≥ 0.
    explicit LinearDomainN(const std::array<double, N>& delta) : delta_(delta) {
        for (double d : delta_)
            if (!(d >= 0.0) || !std::isfinite(d))
                throw Error("linear interval domain half-widths must be finite and >= 0");
    }

    double delta(int i) const { return delta_[i]; }
    const std::array<double, N>& deltas() const { return delta_; }
    /// [−Δ_i, Δ_i].
    Interval variableRange(int i) const { return Interval::symmetric(delta_[i]); }
    bool contains(const std::array<double, N>& x) const {
        for (int i = 0; i < N; ++i)
            if (!(std::abs(x[i]) <= delta_[i]))
                return false;
        return true;
    }

    bool operator==(const LinearDomainN&) const = default;

private:
    std::array<double, N> delta_;
};

template <int N>
class LinearIntervalN {
public:
    using Domain = LinearDomainN<N>;

    /// f(x) = k for some k ∈ value (k may depend on x).
    static LinearIntervalN constant(const Domain& domain, const Interval& value) {
        return LinearIntervalN(domain, value, {});
    }
    /// f(x) = x_i.
    static LinearIntervalN variable(const Domain& domain, int i) {
        std::array<Interval, N> m{};
        m[i] = Interval(1.0);
        return LinearIntervalN(domain, Interval(), m);
    }
    /// F = k + Σ m_i x_i as given.
    static LinearIntervalN affine(const Domain& domain, const Interval& k,
                                  const std::array<Interval, N>& m) {
        return LinearIntervalN(domain, k, m);
    }
    /// Nothing is known: K is the whole line.
    static LinearIntervalN unbounded(const Domain& domain) {
        return LinearIntervalN(domain, Interval::entire(), {});
    }

    const Domain& domain() const { return domain_; }
    /// K.
    const Interval& constantTerm() const { return k_; }
    /// M_i.
    const Interval& coefficient(int i) const { return m_[i]; }

    /// K and every M_i finite.
    bool isBounded() const {
        if (!k_.isBounded())
            return false;
        for (const Interval& m : m_)
            if (!m.isBounded())
                return false;
        return true;
    }

    /// R = K + Σ M_i·[−Δ_i, Δ_i] ⊇ {f(x)}: M_i·[−Δ_i, Δ_i] = [−|M_i|Δ_i, |M_i|Δ_i].
    Interval range() const {
        if (!isBounded())
            return Interval::entire();
        return k_ + Interval::symmetric(spread());
    }
    /// K + Σ M_i·x_i at one point x of the domain.
    Interval evaluate(const std::array<double, N>& x) const {
        Interval r = k_;
        for (int i = 0; i < N; ++i) r += m_[i] * x[i];
        return r;
    }
    /// width(K) + Σ width(M_i)·Δ_i, rounded up (inf when unbounded).
    double errorBound() const {
        if (!isBounded())
            return std::numeric_limits<double>::infinity();
        double e = k_.width();
        for (int i = 0; i < N; ++i) e = addRoundUp(e, axisError(i));
        return e;
    }
    /// width(M_i)·Δ_i, rounded up: axis i's share of errorBound().
    double axisError(int i) const {
        if (!m_[i].isBounded())
            return std::numeric_limits<double>::infinity();
        return mulRoundUp(m_[i].width(), domain_.delta(i));
    }

    /// Σ |M_i|·Δ_i rounded up: the half-width that the linear part adds to K.
    double spread() const {
        double t = 0.0;
        for (int i = 0; i < N; ++i)
            t = addRoundUp(t, mulRoundUp(m_[i].magnitude(), domain_.delta(i)));
        return t;
    }

    /// An unbounded result is made canonical (K whole line, M = 0).
    LinearIntervalN normalized() const { return isBounded() ? *this : unbounded(domain_); }

private:
    LinearIntervalN(const Domain& domain, const Interval& k, const std::array<Interval, N>& m)
        : domain_(domain), k_(k), m_(m) {}

    Domain domain_;
    Interval k_;
    std::array<Interval, N> m_;
};

using LinearDomain = LinearDomainN<4>;
using LinearInterval = LinearIntervalN<4>;

// Sum, difference, negation, scaling: with f = k_f + Σ m_fi x_i and g = k_g + Σ m_gi x_i,
// f ± g = (k_f ± k_g) + Σ (m_fi ± m_gi) x_i and s·f = s k_f + Σ s m_fi x_i, with every new
// coefficient in the interval sum or product of the old ones. A scalar interval S stands for
// any s ∈ S, which may depend on x as well.

template <int N>
LinearIntervalN<N> operator+(const LinearIntervalN<N>& f, const LinearIntervalN<N>& g) {
    assert(f.domain() == g.domain());
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = f.coefficient(i) + g.coefficient(i);
    return LinearIntervalN<N>::affine(f.domain(), f.constantTerm() + g.constantTerm(), m);
}
template <int N>
LinearIntervalN<N> operator-(const LinearIntervalN<N>& f) {
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = -f.coefficient(i);
    return LinearIntervalN<N>::affine(f.domain(), -f.constantTerm(), m);
}
template <int N>
LinearIntervalN<N> operator-(const LinearIntervalN<N>& f, const LinearIntervalN<N>& g) {
    assert(f.domain() == g.domain());
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = f.coefficient(i) - g.coefficient(i);
    return LinearIntervalN<N>::affine(f.domain(), f.constantTerm() - g.constantTerm(), m);
}

template <int N, typename Scalar>
requires std::same_as<Scalar, Interval> || std::same_as<Scalar, double> LinearIntervalN<N>
operator+(const LinearIntervalN<N>& f, const Scalar& s) {
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = f.coefficient(i);
    return LinearIntervalN<N>::affine(f.domain(), f.constantTerm() + s, m);
}
template <int N, typename Scalar>
requires std::same_as<Scalar, Interval> || std::same_as<Scalar, double> LinearIntervalN<N>
operator+(const Scalar& s, const LinearIntervalN<N>& f) {
    return f + s;
}
template <int N, typename Scalar>
requires std::same_as<Scalar, Interval> || std::same_as<Scalar, double> LinearIntervalN<N>
operator-(const LinearIntervalN<N>& f, const Scalar& s) {
    return f + (-s);
}
template <int N, typename Scalar>
requires std::same_as<Scalar, Interval> || std::same_as<Scalar, double> LinearIntervalN<N>
operator-(const Scalar& s, const LinearIntervalN<N>& f) {
    return (-f) + s;
}
template <int N, typename Scalar>
requires std::same_as<Scalar, Interval> || std::same_as<Scalar, double> LinearIntervalN<N>
operator*(const LinearIntervalN<N>& f, const Scalar& s) {
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = f.coefficient(i) * s;
    return LinearIntervalN<N>::affine(f.domain(), f.constantTerm() * s, m).normalized();
}
template <int N, typename Scalar>
requires std::same_as<Scalar, Interval> || std::same_as<Scalar, double> LinearIntervalN<N>
operator*(const Scalar& s, const LinearIntervalN<N>& f) {
    return f * s;
}
/// Unbounded when s may be 0.
template <int N, typename Scalar>
requires std::same_as<Scalar, Interval> || std::same_as<Scalar, double> LinearIntervalN<N>
operator/(const LinearIntervalN<N>& f, const Scalar& s) {
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = f.coefficient(i) / s;
    return LinearIntervalN<N>::affine(f.domain(), f.constantTerm() / s, m).normalized();
}

// Product. f·g = (k_f + Σ_i m_fi x_i)(k_g + Σ_j m_gj x_j)
//            = k_f k_g + Σ_i (k_f m_gi + k_g m_fi) x_i + Σ_i Σ_j m_fi m_gj x_i x_j.
// The new slope k_f m_gi + k_g m_fi lies in K_f·M_gi + K_g·M_fi. The quadratic part is a
// number that goes into the new constant: x_i² ∈ [0, Δ_i²] with m_fi m_gi ∈ M_fi·M_gi, and
// for i < j the pair (m_fi m_gj + m_fj m_gi)·x_i x_j has |x_i x_j| ≤ Δ_iΔ_j, so it lies in
// [−t_ij, t_ij] with t_ij = |M_fi·M_gj + M_fj·M_gi|·Δ_iΔ_j. Hence
//   K_h = K_f K_g + Σ_i M_fi M_gi [0, Δ_i²] + [−Σ t_ij, Σ t_ij],  M_hi = K_f M_gi + K_g M_fi.
template <int N>
LinearIntervalN<N> operator*(const LinearIntervalN<N>& f, const LinearIntervalN<N>& g) {
    assert(f.domain() == g.domain());
    const auto& dom = f.domain();
    if (!f.isBounded() || !g.isBounded())
        return LinearIntervalN<N>::unbounded(dom);
    Interval k = f.constantTerm() * g.constantTerm();
    std::array<Interval, N> m;
    double cross = 0.0;
    for (int i = 0; i < N; ++i) {
        const Interval& fi = f.coefficient(i);
        const Interval& gi = g.coefficient(i);
        k += (fi * gi) * Interval::rangeOfSquare(dom.delta(i));
        for (int j = i + 1; j < N; ++j) {
            const double c = (fi * g.coefficient(j) + f.coefficient(j) * gi).magnitude();
            cross = addRoundUp(cross, mulRoundUp(c, mulRoundUp(dom.delta(i), dom.delta(j))));
        }
        m[i] = f.constantTerm() * gi + g.constantTerm() * fi;
    }
    k += Interval::symmetric(cross);
    return LinearIntervalN<N>::affine(dom, k, m).normalized();
}

// Square: the product rule with g = f, where the same k and m_i appear twice:
// k² ∈ sqr(K), m_i² x_i² ∈ sqr(M_i)·[0, Δ_i²], 2 m_i m_j x_i x_j ∈ [−t_ij, t_ij] with
// t_ij = 2|M_i||M_j|Δ_iΔ_j, and the slope 2 k m_i ∈ 2 K·M_i. Tighter than f·f.
template <int N>
LinearIntervalN<N> sqr(const LinearIntervalN<N>& f) {
    const auto& dom = f.domain();
    if (!f.isBounded())
        return LinearIntervalN<N>::unbounded(dom);
    Interval k = sqr(f.constantTerm());
    std::array<Interval, N> m;
    double cross = 0.0;
    for (int i = 0; i < N; ++i) {
        const Interval& fi = f.coefficient(i);
        k += sqr(fi) * Interval::rangeOfSquare(dom.delta(i));
        for (int j = i + 1; j < N; ++j) {
            const double c = mulRoundUp(2.0 * fi.magnitude(), f.coefficient(j).magnitude());
            cross = addRoundUp(cross, mulRoundUp(c, mulRoundUp(dom.delta(i), dom.delta(j))));
        }
        m[i] = (f.constantTerm() * fi) * 2.0;
    }
    k += Interval::symmetric(cross);
    return LinearIntervalN<N>::affine(dom, k, m).normalized();
}

// Reciprocal, the SPEC's first-order rule. With f(x) = k + Σ m_i x_i and f(x) ∈ R_f:
//   1/f(x) − 1/k = (k − f(x))/(k f(x)) = Σ_i [−m_i/(k f(x))] x_i   (exact, no remainder),
// so k_h = 1/k ∈ 1/K_f and m_hi = −m_i/(k f(x)) ∈ −M_fi/(K_f·R_f), because k ∈ K_f and
// f(x) ∈ R_f. The rule is containment-safe as written; it needs 0 ∉ R_f (which implies
// 0 ∉ K_f ⊆ R_f and 0 ∉ K_f·R_f), else the result is unbounded.
template <int N>
LinearIntervalN<N> reciprocal(const LinearIntervalN<N>& f) {
    const auto& dom = f.domain();
    const Interval r = f.range();
    if (!r.isBounded() || r.containsZero())
        return LinearIntervalN<N>::unbounded(dom);
    const Interval minusInverseKR = -reciprocal(f.constantTerm() * r);
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = f.coefficient(i) * minusInverseKR;
    return LinearIntervalN<N>::affine(dom, reciprocal(f.constantTerm()), m).normalized();
}

namespace detail {

// A smooth unary φ by a second-order expansion around c = mid(K_f) (SPEC 4.2). For each x,
// f(x) = k + Σ m_i x_i ∈ R_f, and c ∈ K_f ⊆ R_f. Taylor with Lagrange remainder:
//   φ(f) = φ(c) + φ'(c)·(f − c) + ½φ''(ξ)·(f − c)², ξ between c and f, so ξ ∈ R_f.
// Put f − c = (k − c) + Σ m_i x_i, with the same k and m_i:
//   φ(f) = [φ(c) + φ'(c)(k − c) + ½φ''(ξ)(f − c)²] + Σ_i φ'(c) m_i x_i.
// The bracket lies in K_h = Φ(c) + Φ'(c)·(K_f − c) + ½·Φ''(R_f)·[0, r²] with
// r = max |R_f − c| ≥ |f − c|, and φ'(c)m_i ∈ M_hi = Φ'(c)·M_fi, where Φ(c) and Φ'(c) are
// interval enclosures of the exact φ(c), φ'(c) (one exact number used for K_h and every M_hi)
// and Φ''(R_f) encloses φ'' over R_f.
template <int N>
LinearIntervalN<N> expandSmooth(const LinearIntervalN<N>& f, const Interval& range, double c,
                                const Interval& phiC, const Interval& dPhiC,
                                const Interval& d2PhiRange) {
    const double r = std::max(subRoundUp(c, range.lower()), subRoundUp(range.upper(), c));
    const Interval k = phiC + dPhiC * (f.constantTerm() - c) +
                       (d2PhiRange * 0.5) * Interval(0.0, mulRoundUp(r, r));
    std::array<Interval, N> m;
    for (int i = 0; i < N; ++i) m[i] = dPhiC * f.coefficient(i);
    return LinearIntervalN<N>::affine(f.domain(), k, m).normalized();
}

}  // namespace detail

/// 1/f by the second-order expansion: φ' = −1/u², φ'' = 2/u³. About twice as tight as
/// reciprocal() on the quadratic term; needs 0 ∉ R_f.
template <int N>
LinearIntervalN<N> reciprocalTaylor(const LinearIntervalN<N>& f) {
    const Interval r = f.range();
    if (!r.isBounded() || r.containsZero())
        return LinearIntervalN<N>::unbounded(f.domain());
    const double c = f.constantTerm().midpoint();
    const Interval inv = reciprocal(Interval(c));
    return detail::expandSmooth(f, r, c, inv, -sqr(inv), 2.0 / (r * sqr(r)));
}

/// √f: φ' = 1/(2√u), φ'' = −1/(4u√u). Needs R_f > 0 (φ'' is unbounded at 0).
template <int N>
LinearIntervalN<N> sqrt(const LinearIntervalN<N>& f) {
    const Interval r = f.range();
    if (!r.isBounded() || !r.isAbove(0.0))
        return LinearIntervalN<N>::unbounded(f.domain());
    const double c = f.constantTerm().midpoint();
    const Interval root = sqrt(Interval(c));
    return detail::expandSmooth(f, r, c, root, 0.5 / root, -0.25 / (r * sqrt(r)));
}

/// 1/√f, used to normalise vectors: φ' = −1/(2u√u), φ'' = 3/(4u²√u). Needs R_f > 0.
template <int N>
LinearIntervalN<N> rsqrt(const LinearIntervalN<N>& f) {
    const Interval r = f.range();
    if (!r.isBounded() || !r.isAbove(0.0))
        return LinearIntervalN<N>::unbounded(f.domain());
    const double c = f.constantTerm().midpoint();
    const Interval inv = reciprocal(sqrt(Interval(c)));
    return detail::expandSmooth(f, r, c, inv, (inv * -0.5) / c, 0.75 / (sqr(r) * sqrt(r)));
}

/// e^f: φ = φ' = φ'' = exp, monotone, so Φ''(R_f) = exp(R_f).
template <int N>
LinearIntervalN<N> exp(const LinearIntervalN<N>& f) {
    const Interval r = f.range();
    if (!r.isBounded())
        return LinearIntervalN<N>::unbounded(f.domain());
    const double c = f.constantTerm().midpoint();
    const Interval e = exp(Interval(c));
    return detail::expandSmooth(f, r, c, e, e, exp(r));
}

/// Ward's w(u) = exp((1 − 1/u²)/σ²) for u = N·H, as one primitive (far tighter than
/// composing exp and division): w' = w·2/(σ²u³), w'' = w·(4/(σ⁴u⁶) − 6/(σ²u⁴)), the latter
/// bounded over R_f by wardSecondDerivativeRange. Needs R_f > 0; σ > 0 (else Error).
template <int N>
LinearIntervalN<N> wardExponential(const LinearIntervalN<N>& f, double sigma) {
    const Interval r = f.range();
    if (!r.isBounded() || !r.isAbove(0.0))
        return LinearIntervalN<N>::unbounded(f.domain());
    const double c = f.constantTerm().midpoint();
    const Interval cc(c);
    const Interval w = wardExponential(cc, sigma);
    const Interval dw = w * 2.0 / (sqr(Interval(sigma)) * sqr(cc) * cc);
    return detail::expandSmooth(f, r, c, w, dw, wardSecondDerivativeRange(r, sigma));
}

/// f/g = f · (1/g), with the SPEC's reciprocal rule.
template <int N>
LinearIntervalN<N> operator/(const LinearIntervalN<N>& f, const LinearIntervalN<N>& g) {
    return f * reciprocal(g);
}

/// The two error bounds of one expression over a cell (the paper's Fig. 16).
struct BoundComparison {
    double constantInterval;  ///< width of the plain interval value over the whole cell
    double linearInterval;    ///< errorBound() of the linear interval value
};

/// Evaluates expr twice: with x_i = the Interval [−Δ_i, Δ_i], and with x_i = the linear
/// variable x_i. expr is generic over its N arguments (a lambda taking `auto`) and uses
/// only operations both types have (+ − × ÷, sqr, sqrt, exp, reciprocal, wardExponential).
template <int N, typename Expr>
BoundComparison compareBounds(const LinearDomainN<N>& domain, Expr&& expr) {
    std::array<Interval, N> boxes;
    std::array<LinearIntervalN<N>, N> vars = [&]<std::size_t... I>(std::index_sequence<I...>) {
        return std::array<LinearIntervalN<N>, N>{
            LinearIntervalN<N>::variable(domain, static_cast<int>(I))...};
    }
    (std::make_index_sequence<N>{});
    for (int i = 0; i < N; ++i) boxes[i] = domain.variableRange(i);
    const Interval constant = std::apply(expr, boxes);
    const LinearIntervalN<N> linear = std::apply(expr, vars);
    return {constant.isBounded() ? constant.width() : std::numeric_limits<double>::infinity(),
            linear.errorBound()};
}

}  // namespace irt
