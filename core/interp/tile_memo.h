// SPDX-License-Identifier: MIT
//
// What one tile of the interpolant renderer remembers from pixel to pixel, to spare the
// pixels of one cell the work the first of them did: the cost model's footprints
// (FootprintMemo) and where the last walks down the linetrees ended (WalkHints). Private
// to interp_renderer.cpp; a tile's memo belongs to the thread rendering the tile.
#pragma once

#include <array>
#include <cstdint>

#include "interp/cell_footprint.h"
#include "interp/interp_renderer.h"

namespace irt {

/// The last few footprints a tile asked for, by face pair and cell bounds: neighbouring
/// pixels ask about the same cells, and a footprint costs a clip and four projections.
struct FootprintMemo {
    struct Entry {
        const FacePair* fp = nullptr;
        RayCoords lo{}, hi{};
        double pixels = 0.0;
    };
    std::array<Entry, 16> entries{};
    unsigned next = 0;

    double get(const FacePair& fp, const RayCoords& lo, const RayCoords& hi, const Camera& camera) {
        // Compared field by field: std::array's == calls memcmp, 2% of a walk frame.
        auto same = [](const RayCoords& a, const RayCoords& b) {
            return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
        };
        for (const Entry& e : entries)
            if (e.fp == &fp && same(e.lo, lo) && same(e.hi, hi))
                return e.pixels;
        Entry& e = entries[next++ % entries.size()];
        e = {&fp, lo, hi, footprintPixels(fp, lo, hi, camera)};
        return e.pixels;
    }
};

/// The deepest cells the tile's last few walks reached. A walk from the root ends where the
/// last walk through the same cells did, so a pixel whose ray lies in such a cell starts
/// there: every cell above it has an interpolant that failed and children, so the root's
/// walk would go down the same way (payloads and children are only added during a frame,
/// and each cell above was touched by that walk, in this frame). Neighbouring pixels mostly
/// end in one cell, and the walk down to it, a cache miss or two per level, was a large
/// part of a slow pixel's time.
struct InterpRenderer::WalkHints {
    /// A remembered cell with its tree, depth and world bounds, so that finding one reads
    /// none of the cells (their coordinates would cost a lattice-to-world map per axis);
    /// and the children the cost model turned down this frame.
    struct Hint {
        Cell* cell = nullptr;
        const Tree* tree = nullptr;
        int depth = -1;
        RayCoords lo{}, hi{};
        RayCoords mid{};  ///< where the children split (the centre, bitwise)
        /// Bit k: child k of the split the cell has or would get is not worth building
        /// (the answer depends on the child and the camera alone, so it holds all frame).
        std::uint16_t unworthy = 0;

        /// The child of split s that holds x: Cell::childContaining's index, from `mid`.
        int childIndex(Split s, const RayCoords& x) const {
            return splitChildIndex(s, x, [&](int axis) { return mid[axis]; });
        }
    };
    std::array<Hint, 4> hints{};
    unsigned next = 0;
    std::uint64_t hinted = 0;  ///< walks that started at a hint

    /// The deepest remembered cell of `tree` that holds x on the side the walk would take at
    /// every split: lo <= x < hi on each axis (a point on a cell's upper face belongs to its
    /// neighbour, or is the root's own face; either way the walk starts from the root).
    int find(const Tree& tree, const RayCoords& x) const {
        int best = -1;
        for (int k = 0; k < int(hints.size()); ++k) {
            const Hint& h = hints[size_t(k)];
            if (h.tree != &tree || (best >= 0 && h.depth <= hints[size_t(best)].depth))
                continue;
            if (x[0] >= h.lo[0] && x[0] < h.hi[0] && x[1] >= h.lo[1] && x[1] < h.hi[1] &&
                x[2] >= h.lo[2] && x[2] < h.hi[2] && x[3] >= h.lo[3] && x[3] < h.hi[3])
                best = k;
        }
        return best;
    }
    /// A slot for a new walk: the oldest.
    int claim() { return int(next++ % hints.size()); }
    /// The walk of `slot` reached `cell`.
    Hint& set(int slot, Cell* cell) {
        Hint& h = hints[size_t(slot)];
        if (h.cell == cell)
            return h;
        h = {cell, &cell->tree(), cell->depth(), cell->corner(0), cell->corner(15), cell->centre(),
             0};
        return h;
    }
};

struct InterpRenderer::TileMemo {
    FootprintMemo footprints;
    WalkHints walks;
};

}  // namespace irt
