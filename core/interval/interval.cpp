// SPDX-License-Identifier: MIT
//
// The parts of interval.h that are not worth inlining: Ward's exponential and the bound of
// its second derivative, which the linear interval version (linear_interval.h) needs.
#include "interval/interval.h"

#include <iomanip>
#include <ostream>

#include "util/error.h"

namespace irt {

namespace {

/// 1/σ² as an interval; σ must be a positive finite roughness.
Interval inverseSquaredSigma(double sigma) {
    if (!(sigma > 0.0) || !std::isfinite(sigma))
        throw Error("Ward roughness must be positive and finite, got " + std::to_string(sigma));
    return reciprocal(sqr(Interval(sigma)));
}

}  // namespace

Interval wardExponential(const Interval& u, double sigma) {
    const Interval a = inverseSquaredSigma(sigma);
    return exp((1.0 - reciprocal(sqr(u))) * a);
}

Interval wardSecondDerivative(const Interval& u, double sigma) {
    // With v = 1/u² and a = 1/σ²: w'' = w·(4a²v³ − 6a v²) = w·v²·(4a²v − 6a).
    const Interval a = inverseSquaredSigma(sigma);
    const Interval v = reciprocal(sqr(u));
    const Interval w = exp((1.0 - v) * a);
    return w * sqr(v) * (sqr(a) * v * 4.0 - a * 6.0);
}

Interval wardSecondDerivativeRange(const Interval& range, double sigma) {
    if (!range.isBounded() || !range.isAbove(0.0))
        return wardSecondDerivative(range, sigma);
    // w''' = 4w·(6σ⁴u⁴ − 9σ²u² + 2)/(σ⁶u⁹), so for u > 0 the only critical points of w'' are
    // σ²u² = (9 ± √33)/12. The extremes of w'' over the range are at its ends or at those
    // points; each is enclosed by evaluating w'' over a tight interval around it.
    Interval result = hull(wardSecondDerivative(Interval(range.lower()), sigma),
                           wardSecondDerivative(Interval(range.upper()), sigma));
    const Interval a = inverseSquaredSigma(sigma);
    const Interval root33 = sqrt(Interval(33.0));
    for (const Interval& s : {(9.0 - root33) / 12.0, (9.0 + root33) / 12.0}) {
        const Interval critical = sqrt(s * a);
        if (const auto inside = intersect(critical, range))
            result = hull(result, wardSecondDerivative(*inside, sigma));
    }
    return result;
}

std::ostream& operator<<(std::ostream& os, const Interval& i) {
    const auto flags = os.flags();
    const auto precision = os.precision();
    os << std::setprecision(17) << '[' << i.lower() << ", " << i.upper() << ']';
    os.flags(flags);
    os.precision(precision);
    return os;
}

}  // namespace irt
