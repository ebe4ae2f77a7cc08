// SPDX-License-Identifier: MIT
//
// Interval arithmetic on doubles, rounded outward: the ground floor of the error bound
// (SPEC 4.2). An Interval [lo, hi] stands for one unknown real number somewhere in it; every
// operation returns an interval that contains every possible exact result. Linear intervals
// (linear_interval.h) are built on top of this type, and the ray-tree and shaft tests use it
// directly.
//
// How the rounding is made outward. IEEE 754 +, −, ×, ÷ and sqrt are correctly rounded to
// nearest, so the exact result of one operation lies within one ulp of the computed one:
// each lower end is moved one ulp down (nextDown) and each upper end one ulp up (nextUp).
// Results that are provably exact keep their value: a sum with a zero operand or a zero
// result, a product with an exact zero factor (so an axis a function ignores has a slope of
// exactly [0, 0]).
// glibc's exp is not correctly rounded; its documented maximum error on x86_64 is 1 ulp
// (glibc manual, "Known Maximum Errors in Math Functions"), so exp pads by 2 ulps on each
// side. All of this assumes the default round-to-nearest mode and no -ffast-math.
//
// Rules that make the type hard to misuse (after pbrt-v4's Interval):
// - The two-number constructor orders its bounds; a NaN bound gives the whole line.
// - There is no implicit conversion to or from double. Interval(0.1) holds the double
//   nearest 0.1, not the real 0.1: build constants that are not doubles with outward bounds.
// - Results that cannot be bounded (division by an interval holding 0, inf − inf, 0 · inf)
//   are the whole line [−inf, inf]; isBounded() tells the caller.
// - width() is rounded up, so it is a safe upper bound for an error budget.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>

namespace irt {

/// The smallest double above v (the same as std::nextafter(v, +inf)); inf and NaN stay.
inline double nextUp(double v) {
    if (!(v < std::numeric_limits<double>::infinity()))
        return v;  // +inf or NaN
    if (v == 0.0)
        return std::numeric_limits<double>::denorm_min();  // +0 and −0
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    return std::bit_cast<double>(v > 0.0 ? bits + 1 : bits - 1);
}

/// The largest double below v (the same as std::nextafter(v, −inf)); −inf and NaN stay.
inline double nextDown(double v) {
    return -nextUp(-v);
}

namespace detail {
/// A rounded sum s = a + b is exact when an operand is 0, and when s is 0 (two doubles that
/// nearly cancel leave an exactly representable difference).
inline bool sumIsExact(double a, double b, double s) {
    return a == 0.0 || b == 0.0 || s == 0.0;
}
}  // namespace detail

/// Upper bounds of a + b, a − b and a · b: one ulp above the rounded result unless it is
/// exact for the reasons above (or a product with a zero factor).
inline double addRoundUp(double a, double b) {
    const double s = a + b;
    return detail::sumIsExact(a, b, s) ? s : nextUp(s);
}
inline double subRoundUp(double a, double b) {
    const double s = a - b;
    return detail::sumIsExact(a, b, s) ? s : nextUp(s);
}
inline double mulRoundUp(double a, double b) {
    const double p = a * b;
    return (a == 0.0 || b == 0.0) && !std::isnan(p) ? p : nextUp(p);
}

class Interval {
public:
    /// [0, 0].
    constexpr Interval() = default;
    /// The single double v; NaN gives the whole line.
    explicit Interval(double v) : lo_(v), hi_(v) {
        if (std::isnan(v))
            *this = entire();
    }
    /// The interval between a and b, in either order; a NaN gives the whole line.
    Interval(double a, double b) : lo_(std::min(a, b)), hi_(std::max(a, b)) {
        if (std::isnan(a) || std::isnan(b))
            *this = entire();
    }

    /// [−inf, inf]: the result of an operation that cannot be bounded.
    static Interval entire() {
        Interval r;
        r.lo_ = -std::numeric_limits<double>::infinity();
        r.hi_ = std::numeric_limits<double>::infinity();
        return r;
    }
    /// [nextDown(lo), nextUp(hi)] for bounds lo ≤ hi that were each rounded to nearest
    /// once; a NaN bound gives the whole line.
    static Interval roundedOutward(double lo, double hi) {
        if (std::isnan(lo) || std::isnan(hi))
            return entire();
        Interval r;
        r.lo_ = nextDown(lo);
        r.hi_ = nextUp(hi);
        return r;
    }
    /// [−r, r] for r ≥ 0.
    static Interval symmetric(double r) { return Interval(-r, r); }
    /// [0, Δ²] rounded up: the range of x² for x ∈ [−Δ, Δ].
    static Interval rangeOfSquare(double delta) { return Interval(0.0, mulRoundUp(delta, delta)); }
    /// [−ΔiΔj, ΔiΔj] rounded outward: the range of xi·xj for xi ∈ [−Δi, Δi], xj ∈ [−Δj, Δj].
    static Interval rangeOfProduct(double deltaI, double deltaJ) {
        return symmetric(mulRoundUp(std::abs(deltaI), std::abs(deltaJ)));
    }

    double lower() const { return lo_; }
    double upper() const { return hi_; }
    /// A double inside the interval near its centre (0 for the whole line, the finite end
    /// of a half-line).
    double midpoint() const {
        if (!isBounded()) {
            if (std::isfinite(lo_))
                return lo_;
            if (std::isfinite(hi_))
                return hi_;
            return lo_ < 0.0 && hi_ > 0.0 ? 0.0 : lo_;
        }
        double m = 0.5 * (lo_ + hi_);
        if (!std::isfinite(m))
            m = 0.5 * lo_ + 0.5 * hi_;
        return std::clamp(m, lo_, hi_);
    }
    /// hi − lo rounded up (inf when unbounded).
    double width() const {
        const double d = hi_ - lo_;
        return d == 0.0 ? 0.0 : nextUp(d);
    }
    /// max |x| over the interval.
    double magnitude() const { return std::max(std::abs(lo_), std::abs(hi_)); }

    /// Both ends finite.
    bool isBounded() const { return std::isfinite(lo_) && std::isfinite(hi_); }
    bool isPoint() const { return lo_ == hi_; }
    bool contains(double v) const { return lo_ <= v && v <= hi_; }
    bool contains(const Interval& i) const { return lo_ <= i.lo_ && i.hi_ <= hi_; }
    bool containsZero() const { return lo_ <= 0.0 && 0.0 <= hi_; }
    /// Every value is > v (resp. < v): the certain comparisons the validity tests need.
    bool isAbove(double v) const { return lo_ > v; }
    bool isBelow(double v) const { return hi_ < v; }

    bool operator==(const Interval&) const = default;

    Interval operator-() const {
        Interval r;
        r.lo_ = -hi_;
        r.hi_ = -lo_;
        return r;
    }
    Interval& operator+=(const Interval& b);
    Interval& operator-=(const Interval& b);
    Interval& operator*=(const Interval& b);
    Interval& operator/=(const Interval& b);

private:
    double lo_ = 0.0;
    double hi_ = 0.0;
};

namespace detail {
/// Outward hull of four products or quotients, each rounded to nearest once.
inline Interval hullOfRounded(double p0, double p1, double p2, double p3) {
    if (std::isnan(p0) || std::isnan(p1) || std::isnan(p2) || std::isnan(p3))
        return Interval::entire();
    return Interval::roundedOutward(std::min(std::min(p0, p1), std::min(p2, p3)),
                                    std::max(std::max(p0, p1), std::max(p2, p3)));
}
}  // namespace detail

// Sums keep the bounds that are exact (see sumIsExact) and widen the others by one ulp; a NaN
// bound (inf − inf) makes the constructor return the whole line.
inline Interval operator+(const Interval& a, const Interval& b) {
    const double lo = a.lower() + b.lower(), hi = a.upper() + b.upper();
    return Interval(detail::sumIsExact(a.lower(), b.lower(), lo) ? lo : nextDown(lo),
                    detail::sumIsExact(a.upper(), b.upper(), hi) ? hi : nextUp(hi));
}
inline Interval operator-(const Interval& a, const Interval& b) {
    const double lo = a.lower() - b.upper(), hi = a.upper() - b.lower();
    return Interval(detail::sumIsExact(a.lower(), b.upper(), lo) ? lo : nextDown(lo),
                    detail::sumIsExact(a.upper(), b.lower(), hi) ? hi : nextUp(hi));
}
/// A bounded interval times the point 0 is exactly 0; otherwise the outward hull of the four
/// endpoint products.
inline Interval operator*(const Interval& a, const Interval& b) {
    if ((a == Interval() && b.isBounded()) || (b == Interval() && a.isBounded()))
        return {};
    return detail::hullOfRounded(a.lower() * b.lower(), a.lower() * b.upper(),
                                 a.upper() * b.lower(), a.upper() * b.upper());
}
/// The whole line when b holds 0.
inline Interval operator/(const Interval& a, const Interval& b) {
    if (b.containsZero())
        return Interval::entire();
    return detail::hullOfRounded(a.lower() / b.lower(), a.lower() / b.upper(),
                                 a.upper() / b.lower(), a.upper() / b.upper());
}

// Mixed operations take the double exactly as it is.
inline Interval operator+(const Interval& a, double s) {
    return a + Interval(s);
}
inline Interval operator+(double s, const Interval& a) {
    return Interval(s) + a;
}
inline Interval operator-(const Interval& a, double s) {
    return a - Interval(s);
}
inline Interval operator-(double s, const Interval& a) {
    return Interval(s) - a;
}
inline Interval operator*(const Interval& a, double s) {
    if ((s == 0.0 && a.isBounded()) || (a == Interval() && std::isfinite(s)))
        return {};
    const double p0 = a.lower() * s, p1 = a.upper() * s;
    if (std::isnan(p0) || std::isnan(p1))
        return Interval::entire();
    return Interval::roundedOutward(std::min(p0, p1), std::max(p0, p1));
}
inline Interval operator*(double s, const Interval& a) {
    return a * s;
}
/// The whole line when s is 0.
inline Interval operator/(const Interval& a, double s) {
    if (s == 0.0)
        return Interval::entire();
    const double q0 = a.lower() / s, q1 = a.upper() / s;
    if (std::isnan(q0) || std::isnan(q1))
        return Interval::entire();
    return Interval::roundedOutward(std::min(q0, q1), std::max(q0, q1));
}
inline Interval operator/(double s, const Interval& a) {
    return Interval(s) / a;
}

inline Interval& Interval::operator+=(const Interval& b) {
    return *this = *this + b;
}
inline Interval& Interval::operator-=(const Interval& b) {
    return *this = *this - b;
}
inline Interval& Interval::operator*=(const Interval& b) {
    return *this = *this * b;
}
inline Interval& Interval::operator/=(const Interval& b) {
    return *this = *this / b;
}

/// 1/a; the whole line when a holds 0.
inline Interval reciprocal(const Interval& a) {
    if (a.containsZero())
        return Interval::entire();
    return Interval::roundedOutward(1.0 / a.upper(), 1.0 / a.lower());
}

/// a², tighter than a·a: [0, max²] when a straddles 0.
inline Interval sqr(const Interval& a) {
    const double l2 = a.lower() * a.lower(), h2 = a.upper() * a.upper();
    if (a.lower() >= 0.0)
        return Interval(std::max(0.0, nextDown(l2)), nextUp(h2));
    if (a.upper() <= 0.0)
        return Interval(std::max(0.0, nextDown(h2)), nextUp(l2));
    return Interval(0.0, nextUp(std::max(l2, h2)));
}

/// √ of the non-negative part of a. An interval that is entirely negative has no square
/// root and gives the whole line; callers for whom a negative part means failure (a
/// discriminant, say) must test a.lower() ≥ 0 themselves.
inline Interval sqrt(const Interval& a) {
    if (a.upper() < 0.0)
        return Interval::entire();
    const double lo = std::sqrt(std::max(a.lower(), 0.0));
    return Interval(std::max(0.0, nextDown(lo)), nextUp(std::sqrt(a.upper())));
}

/// 1/√a; the whole line unless a > 0.
inline Interval rsqrt(const Interval& a) {
    if (!a.isAbove(0.0))
        return Interval::entire();
    return reciprocal(sqrt(a));
}

/// e^a, padded by 2 ulps each side for libm's error.
inline Interval exp(const Interval& a) {
    const double lo = std::exp(a.lower()), hi = std::exp(a.upper());
    return Interval(std::max(0.0, nextDown(nextDown(lo))), nextUp(nextUp(hi)));
}

inline Interval abs(const Interval& a) {
    if (a.lower() >= 0.0)
        return a;
    if (a.upper() <= 0.0)
        return -a;
    return Interval(0.0, std::max(-a.lower(), a.upper()));
}
inline Interval min(const Interval& a, const Interval& b) {
    return Interval(std::min(a.lower(), b.lower()), std::min(a.upper(), b.upper()));
}
inline Interval max(const Interval& a, const Interval& b) {
    return Interval(std::max(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}
/// The smallest interval holding both.
inline Interval hull(const Interval& a, const Interval& b) {
    return Interval(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}
/// The common part, or nothing when a and b are disjoint.
inline std::optional<Interval> intersect(const Interval& a, const Interval& b) {
    const double lo = std::max(a.lower(), b.lower()), hi = std::min(a.upper(), b.upper());
    if (lo > hi)
        return std::nullopt;
    return Interval(lo, hi);
}

/// Ward's exponential w(u) = exp((1 − 1/u²)/σ²) = exp(−tan²δ/σ²) for u = N·H = cos δ.
Interval wardExponential(const Interval& u, double sigma);
/// w''(u) = w(u)·(4/(σ⁴u⁶) − 6/(σ²u⁴)) evaluated in interval arithmetic over u.
Interval wardSecondDerivative(const Interval& u, double sigma);
/// An enclosure of {w''(u) : u ∈ range}, tight: w'' is not monotone, so it is the hull of
/// w'' at the two ends and over the enclosures of its interior critical points.
Interval wardSecondDerivativeRange(const Interval& range, double sigma);

/// "[lo, hi]" with enough digits to tell neighbouring doubles apart.
std::ostream& operator<<(std::ostream& os, const Interval& i);

}  // namespace irt
