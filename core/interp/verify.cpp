// SPDX-License-Identifier: MIT
#include "interp/verify.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/error.h"

namespace irt {

VerifyResult verifyFrame(const Image& interp, const Image& base, double epsilon) {
    if (interp.width() != base.width() || interp.height() != base.height())
        throw Error("verify: the images differ in size");
    VerifyResult r;
    double squared = 0.0;
    for (size_t p = 0; p < base.pixels().size(); ++p) {
        bool bad = false;
        for (int k = 0; k < 3; ++k) {
            const double b = base.pixels()[p][k], v = interp.pixels()[p][k];
            double ratio = std::abs(v - b) / (epsilon * std::max(b, kTau));
            if (std::isnan(ratio))  // a NaN in either image is never within the bound
                ratio = std::numeric_limits<double>::infinity();
            r.maxRatio = std::max(r.maxRatio, ratio);
            if (ratio > 1.0) {
                ++r.violations;
                bad = true;
            }
            // In linear radiance, like the bound, against a peak of 1: clamped to the
            // display's [0, 1] first, two images that differ only above 1 would read as
            // identical ("inf").
            const double d = v - b;
            squared += d * d;
        }
        r.violatingPixels += bad;
    }
    const double mse = squared / (3.0 * double(std::max<size_t>(1, base.pixels().size())));
    // A NaN pixel makes the PSNR NaN ("nan" in the stats), never "inf" (identical images).
    r.psnr = std::isnan(mse) ? mse
             : mse > 0       ? 10.0 * std::log10(1.0 / mse)
                             : std::numeric_limits<double>::infinity();
    return r;
}

}  // namespace irt
