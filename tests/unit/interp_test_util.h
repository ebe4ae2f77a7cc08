// SPDX-License-Identifier: MIT
//
// The interpolant renderer's options for the tests' small images.
#pragma once

#include "interp/interp_renderer.h"

namespace irt {

/// The default options with the paper's cost-model threshold (12 pixels). The tests render
/// 96×72 to 200×150 images, where the default threshold, set for full-size frames, leaves
/// too few cells built to exercise the bounds, the edits and the eviction they test.
inline InterpOptions smallImageOptions() {
    InterpOptions o;
    o.minPixels = InterpOptions::kPaperMinPixels;
    return o;
}

}  // namespace irt
