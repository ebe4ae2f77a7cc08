// SPDX-License-Identifier: MIT
//
// The interpolant renderer's fast path (SPEC 5), the part that runs between frames on the
// thread calling render(): reprojecting the last frame's cells from the new eye (clipped
// back faces, adaptive shaft culling, the GL id buffer), and remembering which cells this
// frame's pixels used. The span fill itself is in the tile loop of render()
// (interp_renderer.cpp).
#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <tuple>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>

#include "interp/interp_renderer.h"
#include "interp/reprojection.h"
#include "render/whitted.h"
#include "util/error.h"
#include "util/parallel.h"

namespace irt {
namespace {

/// The distance from p to the closed box b (0 inside it).
double distanceToBox(const Vec3& p, const Bounds3& b) {
    return glm::length(glm::max(b.lo - p, glm::max(Vec3(0.0), p - b.hi)));
}

}  // namespace

void InterpRenderer::setIdRasterizer(std::unique_ptr<IdRasterizer> rasterizer) {
    rasterizer_ = std::move(rasterizer);
}

void InterpRenderer::reproject(const Camera& camera, InterpFrame& out,
                               std::vector<ReprojectedCell>& table) {
    ReprojectionStats& st = out.reprojection;
    st.lastCells = lastCells_.size();
    const Vec3 eye = camera.eye();
    std::vector<CullItem> items;
    std::vector<std::array<Vec3, 4>> faces;
    std::vector<double> scales;  ///< each item's CullSection::scale
    std::vector<CoveredCell> candidates;
    // Base's eye rays start at their epsilon (WhittedTracer::rayEpsilon: relative, so 3 units
    // at coordinates of 3·10^6) and see past whatever lies nearer. A fast pixel traces no
    // ray to skip it with, so a cell whose object comes that close to the eye is left to the
    // usual paths (ReprojRandomWalk.EveryBundledSceneMovedFarOutStaysWithinEpsilon).
    const double nearEye = 2.0 * WhittedTracer::rayEpsilon(eye);
    for (const CoveredCell& c : lastCells_) {
        if (distanceToBox(eye, bvh_.objectBounds(c.object)) <= nearEye)
            continue;
        const FacePair& fp = trees_[c.object]->trees[c.fp]->facePair();
        const auto face = reprojectedFace(fp, c.cell->corner(0), c.cell->corner(15), eye,
                                          options_.reprojectBetweenPlanes);
        if (!face)
            continue;
        if (const auto behind = behindEye(fp, *face, eye)) {
            ++st.shaftCulls;
            if (hullMayMeetBox(eye, *behind, bvh_.objectBounds(c.object))) {
                ++st.faces;  // the faces that go on are counted with the others below
                ++st.behindCulled;
                continue;
            }
        }
        const double plane = options_.reprojectToHitPlane ? c.cell->payload()->hitPlane : kInfinity;
        const CullSection section = cullSection(fp, *face, eye, plane);
        items.push_back({c.object, &fp, section.box});
        scales.push_back(section.scale);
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
        ReprojectedCell entry{candidates[k], {}};
        bool drawn = false;
        auto draw = [&](const std::array<Vec3, 4>& quad) {
            const IdPolygon p = pixelPolygon(quad, camera, id);
            if (p.count > 0) {
                polygons.push_back(p);
                drawn = true;
            }
            return p.count > 0;
        };
        if (keep[k]) {
            draw(faces[k]);
        } else {
            // A clear piece of the section, drawn where its eye rays cross the back plane.
            const FacePair& fp = *items[k].facePair;
            const double s = scales[k];
            for (const Bounds3& b : partial[k]) {
                std::array<Vec3, 4> quad;
                const double uv[4][2] = {{b.lo[fp.u], b.lo[fp.v]},
                                         {b.hi[fp.u], b.lo[fp.v]},
                                         {b.hi[fp.u], b.hi[fp.v]},
                                         {b.lo[fp.u], b.hi[fp.v]}};
                for (int i = 0; i < 4; ++i) {
                    quad[i][fp.axis] = fp.back;
                    quad[i][fp.u] = eye[fp.u] + (uv[i][0] - eye[fp.u]) / s;
                    quad[i][fp.v] = eye[fp.v] + (uv[i][1] - eye[fp.v]) / s;
                }
                if (draw(quad))
                    entry.pieces.push_back(
                        {quad[0][fp.u], quad[0][fp.v], quad[2][fp.u], quad[2][fp.v]});
            }
        }
        if (drawn)
            table.push_back(std::move(entry));
    }
    st.reprojectedCells = table.size();
    try {
        const auto t0 = std::chrono::steady_clock::now();
        out.ids = rasterizer_->rasterize(camera.width(), camera.height(), polygons);
        st.idBufferSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // The span fill indexes rows and the table by what came back: a rasterizer that
        // returns another size or an id it was not given is broken, not rounded.
        const std::size_t pixels = std::size_t(camera.width()) * std::size_t(camera.height());
        if (out.ids.size() != pixels)
            throw Error("it came back with " + std::to_string(out.ids.size()) + " pixels for " +
                        std::to_string(pixels));
        std::uint64_t idPixels = 0;
        for (const std::uint32_t id : out.ids) {
            if (id > table.size())
                throw Error("it named cell " + std::to_string(id) + " of " +
                            std::to_string(table.size()) + " drawn");
            idPixels += id != 0;
        }
        st.idPixels = idPixels;
        st.available = true;
    } catch (const Error& e) {
        // The frame goes on without the fast path, and so do the next ones.
        st.failure = e.what();
        rasterizer_.reset();
        out.ids.clear();
        table.clear();
        st.reprojectedCells = 0;
    }
}

void InterpRenderer::rememberCoveredCells(const FrameVector<const Cell*>& used,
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
    // Rows in parallel, each block with its cells once by pointer (a block's rows see few
    // cells); then the blocks' cells once, and only the ~10⁴ left are looked at and sorted
    // by the order the id buffer needs, on keys read out of the cells first. Sorting every
    // run of the image's pixels by that order, through the cells, took a fifth of a frame
    // that reuses pixels.
    struct Run {
        const Cell* cell;
        int object;
    };
    auto uniqueRuns = [](std::vector<Run>& runs) {
        std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
            return std::less<const Cell*>()(a.cell, b.cell);
        });
        runs.erase(std::unique(runs.begin(), runs.end(),
                               [](const Run& a, const Run& b) { return a.cell == b.cell; }),
                   runs.end());
    };
    const int w = out.frame.image.width(), h = out.frame.image.height();
    tbb::enumerable_thread_specific<std::vector<Run>> found;
    parallelFor(tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& rows) {
        std::vector<Run> block;
        const Cell* previous = nullptr;
        for (size_t p = size_t(rows.begin()) * size_t(w), end = size_t(rows.end()) * size_t(w);
             p < end; ++p) {
            if (!used[p] || used[p] == previous)
                continue;
            previous = used[p];
            block.push_back({used[p], out.pixels[p].object});
        }
        uniqueRuns(block);
        std::vector<Run>& mine = found.local();
        mine.insert(mine.end(), block.begin(), block.end());
    });
    std::vector<Run> runs;
    for (const CoveredCell& c : lastCells_) runs.push_back({c.cell, c.object});
    for (const std::vector<Run>& mine : found) runs.insert(runs.end(), mine.begin(), mine.end());
    uniqueRuns(runs);

    // By object, face pair and lattice position: a total order that does not depend on
    // where the cells live in memory.
    struct Keyed {
        int object, fp;
        LatticeKey lo, hi;
        const Cell* cell;
    };
    std::vector<Keyed> keyed;
    keyed.reserve(runs.size());
    for (const Run& r : runs)
        keyed.push_back({r.object, r.cell->tree().facePair().index, r.cell->latticeLo(),
                         r.cell->latticeHi(), r.cell});
    std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
        return std::tie(a.object, a.fp, a.lo, a.hi) < std::tie(b.object, b.fp, b.lo, b.hi);
    });
    lastCells_.clear();
    for (const Keyed& k : keyed) lastCells_.push_back({k.object, k.fp, k.cell});
}

}  // namespace irt
