// SPDX-License-Identifier: MIT
//
// The geometry of the linetree visualization (the paper's Figs. 13–14): for every leaf
// cell of one object's linetrees, the rectangle it covers on its face pair's front face
// (drawn blue) and on the back face (drawn pink), as world-space line segments. Cells
// subdivide where radiance or visibility changes, so the rectangles crowd there and the
// subdivision density shows. A face pair whose tree is still its unvisited root is left
// out. Built on the GUI thread from a renderer another thread may be rendering with
// (InterpRenderer::forEachLeafCell is safe for that).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "interp/interp_renderer.h"
#include "linetree/face_pair.h"

namespace irt::ui {

struct LinetreeGeometry {
    std::vector<glm::vec3> front;  ///< line list (two vertices a segment): front-face rectangles
    std::vector<glm::vec3> back;   ///< line list: back-face rectangles
    std::array<FacePair, 6> facePairs{};
    std::array<bool, 6> shown{};  ///< the face pairs that contributed
    std::size_t cells = 0;        ///< leaf cells drawn
    std::size_t validCells = 0;   ///< of which hold a valid interpolant

    bool empty() const { return cells == 0; }
};

/// The front- and back-face rectangles of object `object`'s leaf cells; only the cells
/// holding a valid interpolant when `validOnly`.
LinetreeGeometry linetreeGeometry(const InterpRenderer& renderer, int object,
                                  bool validOnly = false);

}  // namespace irt::ui
