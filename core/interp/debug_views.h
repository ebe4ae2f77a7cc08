// SPDX-License-Identifier: MIT
//
// Debug views of an interp frame (docs/user-guide.md has the legend):
//   paths  the paper's error-coded image: blue-gray interpolated; green failed for
//          occluders or shadows; yellow at a silhouette; pink for nonlinear radiance;
//          orange TIR; dark gray cost model; red not bounded yet (no interpolant);
//          cyan eye inside the face pair; purple fast path (reprojected, SPEC 5, as in the
//          paper's Fig. 21); black background;
//   error  |interp − base| / (ε·max(base, τ)) per pixel (largest channel): 1.0 (white) is
//          the bound, so any pixel at full white is a violation (Fig. 15);
//   bound  the interpolant's error bound e over ε·max(L, τ) per interpolated pixel;
//   reprojection  the id buffer in false colour (one colour per reprojected cell, black
//          where no cell was drawn);
//   spans  fast-path pixels in purple, each scanline span's first pixel green and last red
//          (a one-pixel span is yellow); other pixels the image at a quarter brightness.
#pragma once

#include <string>
#include <vector>

#include "image/image.h"
#include "interp/interp_renderer.h"

namespace irt {

/// The debug views a frame can show, by name.
const std::vector<std::string>& debugViewNames();
/// Those that show something in a frame rendered alone (paths, error, bound): reprojection
/// and spans show the fast path, which needs a last frame.
const std::vector<std::string>& singleFrameDebugViewNames();

/// The RGB colour of a pixel path/reason in the `paths` view.
glm::vec3 pathColour(PixelPath path, SlowReason reason);

/// One row of a debug view's legend: a colour, what it means, and for the `paths` view the
/// share of the frame's pixels that have it (negative where a share means nothing).
struct LegendEntry {
    glm::vec3 colour;
    std::string label;
    double fraction = -1.0;
};

/// The legend of debug view `name` for `frame`: for `paths`, the paths and slow reasons
/// present in the frame, most pixels first; for the others, what their colours mean.
std::vector<LegendEntry> debugViewLegend(const std::string& name, const InterpFrame& frame);

/// Renders debug view `name` of `frame`. `base` (the base frame) is needed by "error" only.
Image debugView(const std::string& name, const InterpFrame& frame, const Image* base,
                double epsilon);

}  // namespace irt
