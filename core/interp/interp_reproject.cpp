// SPDX-License-Identifier: MIT
//
// The interpolant renderer's fast path (SPEC 5), the part that runs between frames on the
// thread calling render(): reprojecting the last frame's cells from the new eye (clipped
// back faces, adaptive shaft culling, the GL id buffer), and remembering which cells this
// frame's pixels used. The span fill itself is in the tile loop of render()
// (interp_renderer.cpp).
#include <algorithm>
#include <chrono>

#include "interp/interp_renderer.h"
#include "interp/reprojection.h"
#include "util/error.h"

namespace irt {
namespace {

/// Orders covered cells by object, face pair and lattice position: a total order that does
/// not depend on where the cells live in memory.
template <typename Covered>
bool coveredBefore(const Covered& a, const Covered& b) {
    if (a.object != b.object)
        return a.object < b.object;
    if (a.fp != b.fp)
        return a.fp < b.fp;
    if (a.cell->latticeLo() != b.cell->latticeLo())
        return a.cell->latticeLo() < b.cell->latticeLo();
    return a.cell->latticeHi() < b.cell->latticeHi();
}

}  // namespace

void InterpRenderer::setIdRasterizer(std::unique_ptr<IdRasterizer> rasterizer) {
    rasterizer_ = std::move(rasterizer);
}

void InterpRenderer::reproject(const Camera& camera, InterpFrame& out,
                               std::vector<CoveredCell>& table) {
    ReprojectionStats& st = out.reprojection;
    st.lastCells = lastCells_.size();
    const Vec3 eye = camera.eye();
    std::vector<CullItem> items;
    std::vector<std::array<Vec3, 4>> faces;
    std::vector<CoveredCell> candidates;
    for (const CoveredCell& c : lastCells_) {
        const FacePair& fp = trees_[c.object]->trees[c.fp]->facePair();
        const auto face = reprojectedFace(fp, c.cell->corner(0), c.cell->corner(15), eye,
                                          options_.reprojectBetweenPlanes);
        if (!face)
            continue;
        if (const auto behind = behindEye(fp, *face, eye)) {
            ++st.faces;
            ++st.shaftCulls;
            if (hullMayMeetBox(eye, *behind, bvh_.objectBounds(c.object))) {
                ++st.behindCulled;
                continue;
            }
            --st.faces;  // counted with the others below
        }
        Bounds3 box;
        for (const Vec3& q : *face) box.extend(q);
        items.push_back({c.object, &fp, box});
        faces.push_back(*face);
        candidates.push_back(c);
    }
    st.faces += items.size();
    CullStats cull;
    std::vector<CullPiece> pieces;
    const std::vector<char> keep =
        cullAdaptive(bvh_, eye, items, &cull, &pieces, options_.reprojectPieceDepth);
    st.shaftCulls += cull.shaftTests;
    st.boxTests = cull.boxTests;
    st.culledCells += cull.rejected;
    st.pieces = cull.pieces;
    // Whole faces, then the clear pieces of the others (in item order), each cell one id.
    std::vector<std::vector<Bounds3>> partial(items.size());
    for (const CullPiece& p : pieces) partial[p.item].push_back(p.box);
    std::vector<IdPolygon> polygons;
    for (size_t k = 0; k < items.size(); ++k) {
        const std::uint32_t id = std::uint32_t(table.size() + 1);
        bool drawn = false;
        auto draw = [&](const std::array<Vec3, 4>& quad) {
            const IdPolygon p = pixelPolygon(quad, camera, id);
            if (p.count > 0) {
                polygons.push_back(p);
                drawn = true;
            }
        };
        if (keep[k]) {
            draw(faces[k]);
        } else {
            const FacePair& fp = *items[k].facePair;
            for (const Bounds3& b : partial[k]) {
                std::array<Vec3, 4> quad;
                const double uv[4][2] = {{b.lo[fp.u], b.lo[fp.v]},
                                         {b.hi[fp.u], b.lo[fp.v]},
                                         {b.hi[fp.u], b.hi[fp.v]},
                                         {b.lo[fp.u], b.hi[fp.v]}};
                for (int i = 0; i < 4; ++i) {
                    quad[i][fp.axis] = fp.back;
                    quad[i][fp.u] = uv[i][0];
                    quad[i][fp.v] = uv[i][1];
                }
                draw(quad);
            }
        }
        if (drawn)
            table.push_back(candidates[k]);
    }
    st.reprojectedCells = table.size();
    try {
        const auto t0 = std::chrono::steady_clock::now();
        out.ids = rasterizer_->rasterize(camera.width(), camera.height(), polygons);
        st.idBufferSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        st.available = true;
    } catch (const Error& e) {
        // The frame goes on without the fast path, and so do the next ones.
        st.failure = e.what();
        rasterizer_.reset();
        out.ids.clear();
        table.clear();
        st.reprojectedCells = 0;
        return;
    }
    st.idPixels = std::uint64_t(out.ids.size() - std::count(out.ids.begin(), out.ids.end(), 0u));
}

void InterpRenderer::rememberCoveredCells(const std::vector<const Cell*>& used,
                                          const InterpFrame& out) {
    // The cells this frame's pixels used are the next frame's to reproject. A cancelled
    // frame used only part of what it would have: keep the last frame's cells too (an
    // interactive viewer cancels often; its next frame should still find them), touched
    // now so that the sweep below keeps them as it keeps this frame's.
    if (out.frame.cancelled) {
        for (const CoveredCell& c : lastCells_) c.cell->touch(frame_);
    } else {
        lastCells_.clear();
    }
    const Cell* previous = nullptr;
    for (size_t p = 0; p < used.size(); ++p) {
        if (!used[p] || used[p] == previous)
            continue;
        previous = used[p];
        lastCells_.push_back({out.pixels[p].object, used[p]->tree().facePair().index, used[p]});
    }
    std::sort(lastCells_.begin(), lastCells_.end(), coveredBefore<CoveredCell>);
    lastCells_.erase(
        std::unique(lastCells_.begin(), lastCells_.end(),
                    [](const CoveredCell& a, const CoveredCell& b) { return a.cell == b.cell; }),
        lastCells_.end());
}

}  // namespace irt
