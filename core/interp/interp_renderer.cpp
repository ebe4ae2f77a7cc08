// SPDX-License-Identifier: MIT
#include "interp/interp_renderer.h"

#include <algorithm>
#include <chrono>
#include <new>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "interp/cell_footprint.h"
#include "interp/coverage.h"
#include "interp/eye_directions.h"
#include "interp/tile_memo.h"
#include "linetree/face_pair.h"
#include "render/tiles.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/tick_clock.h"

namespace irt {
namespace {

/// Counts a frame's pixels by path, and its slow pixels by reason and finer reason, rows in
/// parallel. Details are static strings: counted by address (a string map per slow pixel
/// cost a tenth of a frame), then by text.
void countPaths(InterpFrame& out, int width) {
    struct Counts {
        std::array<std::uint64_t, size_t(PixelPath::Count)> paths{};
        std::array<std::uint64_t, size_t(SlowReason::Count)> reasons{};
        std::vector<std::pair<const char*, std::uint64_t>> details;
    };
    tbb::enumerable_thread_specific<Counts> counts;
    const int height = width > 0 ? int(out.pixels.size() / size_t(width)) : 0;
    parallelFor(tbb::blocked_range<int>(0, height, 16), [&](const tbb::blocked_range<int>& rows) {
        Counts& c = counts.local();
        size_t last = 0;
        for (size_t p = size_t(rows.begin()) * size_t(width),
                    end = size_t(rows.end()) * size_t(width);
             p < end; ++p) {
            const PixelInfo& px = out.pixels[p];
            ++c.paths[size_t(px.path)];
            if (px.path != PixelPath::Slow)
                continue;
            ++c.reasons[size_t(px.reason)];
            const char* d = px.detail ? px.detail : slowReasonName(px.reason);
            if (last >= c.details.size() || c.details[last].first != d) {
                last = 0;
                while (last < c.details.size() && c.details[last].first != d) ++last;
                if (last == c.details.size())
                    c.details.push_back({d, 0});
            }
            ++c.details[last].second;
        }
    });
    for (const Counts& c : counts) {
        for (size_t k = 0; k < c.paths.size(); ++k) out.paths[k] += c.paths[k];
        for (size_t k = 0; k < c.reasons.size(); ++k) out.reasons[k] += c.reasons[k];
        for (const auto& [d, n] : c.details) out.details[d] += n;
    }
}

}  // namespace

InterpRenderer::InterpRenderer(const Scene& scene, const InterpOptions& options)
    : scene_(&scene),
      options_(options),
      tracer_(std::in_place, scene),
      bvh_(scene),
      bounder_(std::in_place, scene, bvh_),
      rayTrees_(std::make_unique<RayTreeTable>()),
      cells16_(16 * sizeof(Cell), alignof(Cell)),
      cells4_(4 * sizeof(Cell), alignof(Cell)),
      interpolantPool_(sizeof(Interpolant), alignof(Interpolant)) {
    if (options_.evictAge < 1)
        throw Error("InterpOptions: evictAge must be at least 1 frame");
    for (const SceneObject& o : scene.objects()) trees_.push_back(makeTrees(o));
}

std::unique_ptr<InterpRenderer::ObjectTrees> InterpRenderer::makeTrees(const SceneObject& o) {
    const double sceneSize = std::max(1e-9, glm::length(scene_->bounds().diagonal()));
    auto t = std::make_unique<ObjectTrees>();
    Bounds3 b = o.bounds();
    // Empty bounds (an intersection of parts whose boxes are apart) hold no surface, so no
    // ray hits the object and its trees are never walked: a point will do for them.
    if (b.isEmpty())
        b = Bounds3{Vec3(0.0), Vec3(0.0)};
    // At least 2^-40 of the box's magnitude, so that a box far from the origin gets a
    // thickness its coordinates can hold (a unit sphere at 10^17 once got none).
    const double magnitude = std::max({std::fabs(b.lo.x), std::fabs(b.lo.y), std::fabs(b.lo.z),
                                       std::fabs(b.hi.x), std::fabs(b.hi.y), std::fabs(b.hi.z)});
    const double thickness = std::max(1e-3 * std::max(glm::length(b.diagonal()), 1e-6 * sceneSize),
                                      std::ldexp(magnitude, -40));
    const auto pairs = makeFacePairs(b, thickness);
    for (int fp = 0; fp < 6; ++fp) {
        t->trees[fp] = std::make_unique<Tree>(pairs[fp], LinetreeBlocks{&cells16_, &cells4_},
                                              InterpolantDelete{this});
        t->samples[fp] = std::make_unique<LatticeCache<Sample>>(&sampleArena_);
    }
    return t;
}

InterpRenderer::~InterpRenderer() = default;

Color InterpRenderer::shadePixel(const Camera& camera, int i, int j, RayCounts& counts,
                                 PixelInfo& info, const Cell** used, double* buildSeconds,
                                 TileMemo& memo, PixelRecord* record, PixelLightPart* recordUnits) {
    *used = nullptr;
    auto timedInterpolant = [&](int object, ObjectTrees& trees, int fp,
                                Cell& cell) -> const Interpolant& {
        const auto t0 = std::chrono::steady_clock::now();
        const Interpolant& in = interpolant(object, trees, fp, cell, counts);
        *buildSeconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return in;
    };
    const Ray ray = camera.eyeRay(i, j);
    ++counts.eye;
    Hit hit;
    if (!scene_->intersect(ray, WhittedTracer::rayEpsilon(ray.origin), kInfinity, &hit)) {
        info.path = PixelPath::Background;
        if (record)
            record->reset();
        return scene_->settings().background;
    }
    info.object = hit.object;
    ObjectTrees& trees = *trees_[hit.object];
    const int fp = facePairIndex(ray.dir);
    Tree& tree = *trees.trees[fp];
    auto slow = [&](SlowReason r, const char* detail = nullptr) {
        info.path = PixelPath::Slow;
        info.reason = r;
        info.detail = detail;
        if (!record)
            return tracer_->shade(ray, hit, 0, counts);
        // Reused per thread: assign() keeps the light list's capacity.
        thread_local ShadeRecord sr;
        sr.reflected.reset();
        sr.refracted.reset();
        sr.tir = false;
        const Color c = tracer_->shade(ray, hit, 0, counts, &sr);
        recordTraced(sr, hit, c, record, recordUnits);
        return c;
    };
    // The linetree's lines start at the front face, the eye ray at the eye. Their first hits
    // on o agree when the eye ray enters o (o is a primitive, hence convex, or flat): the
    // line meets a convex solid in one interval and the eye lies outside it.
    const SceneObject& object = scene_->objects()[hit.object];
    const bool solid = object.isCsg() || std::get<Shape>(object.geometry).isSolid();
    if (solid && glm::dot(hit.surface.n, ray.dir) >= 0.0)
        return slow(SlowReason::EyeInside);
    // A CSG solid is not convex: a line may leave and re-enter it. An eye outside its
    // bounds still agrees with the line, whose part before the eye misses the bounds.
    if (object.isCsg()) {
        const Bounds3 b = object.bounds();
        const Vec3& e = ray.origin;
        if (e.x >= b.lo.x && e.x <= b.hi.x && e.y >= b.lo.y && e.y <= b.hi.y && e.z >= b.lo.z &&
            e.z <= b.hi.z)
            return slow(SlowReason::EyeInside);
    }
    const RayCoords x = toCoords(tree.facePair(), ray);
    Cell* cell = &tree.root();
    // Where a walk of this tile already went (WalkHints): that cell has its payload.
    int hint = memo.walks.find(tree, x);
    if (hint >= 0) {
        cell = memo.walks.hints[size_t(hint)].cell;
        ++memo.walks.hinted;
    } else if (!cell->contains(x)) {
        return slow(SlowReason::Unbounded);
    }
    // The cost model (SPEC 6) decides only whether to build: a cell whose interpolant exists
    // is used whatever its footprint. Whether a cell gets built depends on the cell and the
    // camera alone, so the frame is the same whichever pixel reaches it first.
    // A frame that reuses the last one's pixels builds nothing: its few other pixels are
    // traced at once, and the interpolants come back when the camera moves (interp_pixels).
    auto worthBuilding = [&](const RayCoords& lo, const RayCoords& hi) {
        return buildsAllowed_ &&
               memo.footprints.get(tree.facePair(), lo, hi, camera) >= options_.minPixels;
    };
    const Interpolant* in = cell->payload();
    if (!in) {
        if (!worthBuilding(cell->corner(0), cell->corner(15)))
            return slow(SlowReason::CostModel,
                        buildsAllowed_ ? nullptr : "traced in a frame that reuses pixels");
        in = &timedInterpolant(hit.object, trees, fp, *cell);
    }
    for (;;) {
        cell->touch(frame_);  // SPEC 7: eviction keeps what recent frames walked
        if (hint < 0)
            hint = memo.walks.claim();  // only for a walk that reaches a payload
        WalkHints::Hint& here = memo.walks.set(hint, cell);
        if (in->valid) {
            // The eye ray's hit is the line's first hit on the cell's face (coverage), so
            // its own (u,v) is the one the base tracer shades with.
            const Color c = in->at(here.lo, here.hi, x, hit.surface.uv);
            info.path = PixelPath::Interpolate;
            info.bound = float(in->bound);
            *used = cell;
            if (record)
                recordInterpolated(hit.object, fp, *in, hit.surface.p, record);
            return c;
        }
        // Subdivide: the four-way split along the axes that carry the error when the bound
        // failed (SPEC 6), all four axes otherwise; but only into a child that the cost
        // model says is worth an interpolant.
        Split split = cell->split();
        if (split == Split::None) {
            split = Split::All16;
            if (in->reason == SlowReason::Nonlinearity && std::isfinite(in->axisError[0])) {
                const double ac = in->axisError[0] + in->axisError[2];
                const double bd = in->axisError[1] + in->axisError[3];
                if (ac > 2 * bd && cell->canSplit(Split::AC))
                    split = Split::AC;
                if (bd > 2 * ac && cell->canSplit(Split::BD))
                    split = Split::BD;
            }
            if (!cell->canSplit(split))
                return slow(in->reason, in->detail);
        }
        Cell* child = cell->childContaining(x);
        const Interpolant* next = child ? child->payload() : nullptr;
        if (!next) {
            // Neighbouring pixels ask about the same few children.
            const unsigned bit = 1u << here.childIndex(split, x);
            if (here.unworthy & bit)
                return slow(in->reason, in->detail);
            RayCoords lo, hi;
            cell->childBounds(split, x, &lo, &hi);
            if (!worthBuilding(lo, hi)) {
                here.unworthy = std::uint16_t(here.unworthy | bit);
                return slow(in->reason, in->detail);
            }
            tree.ensureChildren(*cell, split);
            child = cell->childContaining(x);
            next = &timedInterpolant(hit.object, trees, fp, *child);
        }
        cell = child;
        in = next;
    }
}

InterpFrame InterpRenderer::render(const Camera& camera, const RenderOptions& options,
                                   RenderObserver* observer, const CancelToken* cancel) {
    beginFrame();
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
    const auto start = Clock::now();
    const std::uint64_t tracedBefore = traced_.load();
    const int w = camera.width(), h = camera.height();
    const int tiles = tileCount(w, h, options.tileSize);

    InterpFrame out;
    out.frame.image = Image(w, h);
    out.pixels.assign(size_t(w) * h, {});

    // The pixel cache: the last frame's pixels are reused when the camera has not moved
    // (interp_pixels.cpp); then nothing is reprojected, every other pixel is rendered.
    const bool recording = options_.reusePixels;
    const bool reuse = recording && pixelCacheMatches(camera);
    const int pixelLights = int(scene_->lights().size());
    if (recording && !reuse) {
        pixels_.valid = false;
        pixels_.width = w;
        pixels_.height = h;
        pixels_.lights = pixelLights;
        pixels_.records.assign(size_t(w) * h, PixelRecord{});
        pixels_.cells.assign(size_t(w) * h, nullptr);
        pixels_.trees.clear();
        pixels_.units.assign(
            pixelLights <= kMaxPixelLights ? size_t(w) * h * size_t(pixelLights) : 0, {});
        pixels_.uv.assign(size_t(w) * h, {});
    }
    // After an edit, with the camera where it was (the studio's slider), the pixels the edit
    // reached are traced rather than interpolants built for them: also when the edit left
    // no pixel to reuse (a light moved).
    buildsAllowed_ = !(recording && (reuse || (editedSinceFrame_ && sameCameraAsCache(camera))));
    if (buildsAllowed_ && samplesStale_)
        dropStaleSamples();
    std::vector<std::uint64_t> tileReused(tiles, 0);
    std::vector<double> tileReuseTime(tiles, 0.0);

    // SPEC 5: reproject the last frame's cells into the id buffer.
    std::vector<ReprojectedCell> table;
    const auto reprojectStart = Clock::now();
    if (rasterizer_ && !lastCells_.empty() && !reuse) {
        // Culling runs one task per object, on as many threads as the tiles will.
        tbb::task_arena arena(effectiveThreads(options.threads));
        arenaExecute(arena, [&] { reproject(camera, out, table); });
    } else
        out.reprojection.available = rasterizer_ != nullptr;
    out.reprojectSeconds = seconds(Clock::now() - reprojectStart);
    const bool haveIds = !out.ids.empty();
    const EyeDirections directions(camera);

    FrameVector<const Cell*> used(size_t(w) * h, nullptr);
    std::vector<RayCounts> tileRays(tiles);
    using PathTimes = std::array<double, size_t(PixelPath::Count)>;
    std::vector<PathTimes> tileTimes(tiles, PathTimes{});
    std::vector<PathTimes> tileBuildByPath(tiles, PathTimes{});
    std::vector<std::uint64_t> tileSpans(tiles, 0);
    std::vector<std::uint64_t> tileHinted(tiles, 0);
    forEachTile(w, h, options, observer, cancel, [&](const Tile& t) {
        RayCounts& counts = tileRays[t.index];
        PathTimes& times = tileTimes[t.index];
        TileMemo memo;
        // One tick read per pixel: each pixel's time runs from the last read to the next.
        // The tile's times are kept in ticks and turned into seconds at its end.
        const TickTimer timer;
        std::uint64_t tick = readTicks();
        auto lap = [&] {
            const std::uint64_t now = readTicks();
            const double dt = double(now - tick);
            tick = now;
            return dt;
        };
        bool reusing = false;  ///< the last pixels were reused, their time not yet read
        const Cell* reuseTouched = nullptr;  ///< the cell the last reused pixel touched
        // The usual paths (interpolate, slow, background) for one pixel, timed.
        auto shade = [&](int i, int j) {
            const size_t p = size_t(j) * w + i;
            double build = 0.0;
            Color c;
            if (reuse && reusePixel(camera, i, j, &c, out.pixels[p], &used[p], &reuseTouched)) {
                // Timed in runs (a clock read per pixel would cost more than the copy).
                ++tileReused[t.index];
                reusing = true;
                out.frame.image.at(i, j) = glm::vec3(c);
                return;
            }
            if (reusing) {
                tileReuseTime[t.index] += lap();
                reusing = false;
            }
            {
                PixelRecord* rec = recording ? &pixels_.records[p] : nullptr;
                PixelLightPart* units = rec && pixelLights <= kMaxPixelLights && pixelLights > 0
                                            ? &pixels_.units[p * size_t(pixelLights)]
                                            : nullptr;
                c = shadePixel(camera, i, j, counts, out.pixels[p], &used[p], &build, memo, rec,
                               units);
                if (rec) {
                    pixels_.cells[p] = used[p];
                    rec->path = std::uint8_t(out.pixels[p].path);
                    rec->reason = std::uint8_t(out.pixels[p].reason);
                    rec->detail = out.pixels[p].detail;
                    rec->dirty = false;
                }
            }
            out.frame.image.at(i, j) = glm::vec3(c);
            times[size_t(out.pixels[p].path)] += lap();
            tileBuildByPath[t.index][size_t(out.pixels[p].path)] += build;
        };
        for (int j = t.y0; j < t.y1; ++j) {
            if (reusing) {
                tileReuseTime[t.index] += lap();
                reusing = false;
            }
            const std::uint32_t* rowIds = haveIds ? &out.ids[size_t(j) * w] : nullptr;
            for (int i = t.x0; i < t.x1;) {
                const std::uint32_t id = rowIds ? rowIds[i] : 0;
                if (id == 0) {
                    shade(i++, j);
                    continue;
                }
                // A span: the pixels of this row (and tile) with the same id share the
                // cell, its interpolant and its face pair; each pixel is interpolated at
                // its own eye ray's coordinates, and one whose ray is not in the cell (an
                // edge pixel GL rounded in) or leads away from it takes the usual paths.
                int end = i + 1;
                while (end < t.x1 && rowIds[end] == id) ++end;
                ++tileSpans[t.index];
                const ReprojectedCell& drawn = table[id - 1];
                const CoveredCell& c = drawn.covered;
                const FacePair& fp = trees_[c.object]->trees[c.fp]->facePair();
                const Interpolant& in = *c.cell->payload();
                const RayCoords lo = c.cell->corner(0), hi = c.cell->corner(15);
                const Vec3& eye = camera.eye();
                const double ek = eye[fp.axis], tf = fp.front - ek, tb = fp.back - ek;
                const Vec3 rowStart = directions(0, j);
                for (; i < end; ++i) {
                    const Vec3 d = rowStart + double(i) * directions.dx;
                    const double dk = d[fp.axis];
                    bool inside = dk * fp.sign > 0.0;
                    RayCoords x{};
                    if (inside) {
                        const double ru = d[fp.u] / dk, rv = d[fp.v] / dk;
                        x = {std::fma(tf, ru, eye[fp.u]), std::fma(tf, rv, eye[fp.v]),
                             std::fma(tb, ru, eye[fp.u]), std::fma(tb, rv, eye[fp.v])};
                        for (int k = 0; k < 4 && inside; ++k)
                            inside = x[k] >= lo[k] && x[k] <= hi[k];
                        // (x[2], x[3]): where the ray crosses the back plane.
                        if (inside && !drawn.pieces.empty())
                            inside = std::any_of(drawn.pieces.begin(), drawn.pieces.end(),
                                                 [&](const auto& r) {
                                                     return x[2] >= r[0] && x[3] >= r[1] &&
                                                            x[2] <= r[2] && x[3] <= r[3];
                                                 });
                    }
                    if (!inside) {
                        times[size_t(PixelPath::Fast)] += lap();
                        shade(i, j);
                        continue;
                    }
                    // A textured face is looked up at the ray's own (u,v), where it meets the
                    // face's plane; a pixel that rounding could put in either check takes
                    // the usual paths too.
                    const std::optional<Vec2> uv = in.uvAlong(eye, d);
                    if (!uv) {
                        times[size_t(PixelPath::Fast)] += lap();
                        shade(i, j);
                        continue;
                    }
                    const Color radiance = in.at(lo, hi, x, *uv);
                    const size_t p = size_t(j) * w + i;
                    PixelInfo& info = out.pixels[p];
                    info.path = PixelPath::Fast;
                    info.object = c.object;
                    info.bound = float(in.bound);
                    used[p] = c.cell;
                    c.cell->touch(frame_);  // SPEC 7: keep what this frame used
                    out.frame.image.at(i, j) = glm::vec3(radiance);
                    if (recording) {
                        // The hit lies before the back plane: the eye segment to x's back
                        // point holds the eye segment to the hit.
                        Vec3 back;
                        back[fp.axis] = fp.back;
                        back[fp.u] = x[2];
                        back[fp.v] = x[3];
                        PixelRecord& rec = pixels_.records[p];
                        recordInterpolated(c.object, c.fp, in, back, &rec);
                        rec.path = std::uint8_t(PixelPath::Fast);
                        rec.dirty = false;
                        pixels_.cells[p] = c.cell;
                    }
                }
                times[size_t(PixelPath::Fast)] += lap();
            }
        }
        if (reusing)
            tileReuseTime[t.index] += lap();
        const double perTick = timer.secondsPerTick();
        for (double& ticks : times) ticks *= perTick;
        tileReuseTime[t.index] *= perTick;
        tileHinted[t.index] = memo.walks.hinted;
    });

    for (const RayCounts& r : tileRays) out.frame.rays += r;
    for (int t = 0; t < tiles; ++t) {
        for (size_t p = 0; p < tileTimes[t].size(); ++p) out.pathSeconds[p] += tileTimes[t][p];
        for (size_t p = 0; p < tileTimes[t].size(); ++p)
            out.buildSeconds[p] += tileBuildByPath[t][p];
        out.reprojection.spans += tileSpans[t];
        out.hintedWalks += tileHinted[t];
        out.reusedPixels += tileReused[t];
        out.reuseSeconds += tileReuseTime[t];
    }
    tbb::task_arena after(effectiveThreads(options.threads));
    arenaExecute(after, [&] { countPaths(out, w); });
    out.frame.pixels.base = out.paths[size_t(PixelPath::Slow)];
    out.frame.pixels.total = std::uint64_t(w) * h;
    out.sampleRays = traced_.load() - tracedBefore;
    out.frame.cancelled = cancel && cancel->cancelled();

    if (!out.frame.cancelled)
        editedSinceFrame_ = false;
    if (recording) {
        pixels_.valid = !out.frame.cancelled;
        if (pixels_.valid) {
            const EyeDirections d(camera);
            pixels_.eye = camera.eye();
            pixels_.d00 = d.d00;
            pixels_.dx = d.dx;
            pixels_.dy = d.dy;
            pixels_.image = out.frame.image;
        }
    }
    arenaExecute(after, [&] { rememberCoveredCells(used, out); });
    // Between frames, no walker running: measure the cache and sweep it if over the cap.
    // The cells just used were touched this frame, so lastCells_ stays valid.
    out.memory = finishFrame();
    out.frame.wallMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return out;
}

InterpTotals InterpRenderer::totals() const {
    InterpTotals t;
    t.interpolantsBuilt = built_.load();
    t.interpolantsValid = valid_.load();
    t.sampleLookups = lookups_.load();
    t.samplesTraced = traced_.load();
    for (const auto& o : trees_) {
        for (int fp = 0; fp < 6; ++fp) {
            t.linetreeBytes += o->trees[fp]->bytes();
            t.cells += o->trees[fp]->cellCount();
            t.sampleBytes += o->samples[fp]->bytes();
        }
    }
    t.rayTreeBytes = rayTrees_->bytes();
    t.rayTrees = rayTrees_->size();
    return t;
}

void InterpRenderer::forEachLeafCell(
    int object,
    const std::function<void(int, const FacePair&, const RayCoords&, const RayCoords&, bool)>& f)
    const {
    if (object < 0 || size_t(object) >= trees_.size())
        return;
    for (int fp = 0; fp < 6; ++fp) {
        const Tree& tree = *trees_[size_t(object)]->trees[fp];
        tree.forEachLeaf([&](const Cell& c) {
            const Interpolant* in = c.payload();
            f(fp, tree.facePair(), c.corner(0), c.corner(15), in && in->valid);
        });
    }
}

}  // namespace irt
