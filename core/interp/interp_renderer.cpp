// SPDX-License-Identifier: MIT
#include "interp/interp_renderer.h"

#include <algorithm>
#include <chrono>
#include <new>
#include <numeric>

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

using PathTimes = std::array<double, size_t(PixelPath::Count)>;  ///< seconds (or ticks) by path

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
        // The pixel cache keeps far smaller trees than this (PixelTree::kNodes); a larger
        // one stays Traced, and its record need not grow past the budget.
        int nodesLeft = kMaxRecordedNodes;
        sr.nodesLeft = &nodesLeft;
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

struct InterpRenderer::FrameWork {
    const Camera& camera;
    const EyeDirections directions;
    const std::vector<ReprojectedCell>& table;  ///< id − 1 → the cell drawn with that id
    const bool haveIds;                         ///< out.ids holds this frame's id buffer
    const bool reuse;      ///< the pixel cache matches the camera: reuse its pixels
    const bool recording;  ///< InterpOptions::reusePixels: record every pixel for the next
    const int pixelLights;
    // Written by the tiles, each at its own pixels only.
    InterpFrame& out;
    FrameVector<const Cell*>& used;
};

struct InterpRenderer::TileTotals {
    RayCounts rays;
    PathTimes seconds{};       ///< thread time by path, builds included
    PathTimes buildSeconds{};  ///< of that, building interpolants, by the path of the pixel
    std::uint64_t spans = 0;   ///< runs of one id in a row
    std::uint64_t hinted = 0;  ///< walks that started at a hint (WalkHints)
    std::uint64_t reused = 0;  ///< pixels taken from the pixel cache
    std::uint64_t relit = 0;   ///< of those, shaded again at their kept hit
    double reuseSeconds = 0.0;
};

/// One tile on one worker: the fast path's spans where the id buffer names a cell, the usual
/// paths for every other pixel. One tick read per pixel: each pixel's time runs from the
/// last read to the next and is charged to the pixel's path. The times stay in ticks until
/// the tile ends.
class InterpRenderer::TileWork {
public:
    TileWork(InterpRenderer& renderer, const FrameWork& frame, const Tile& tile, TileTotals& totals)
        : r_(renderer), f_(frame), tile_(tile), totals_(totals), tick_(readTicks()) {}

    void run() {
        const int w = f_.camera.width();
        for (int j = tile_.y0; j < tile_.y1; ++j) {
            endReuseRun();
            const std::uint32_t* rowIds = f_.haveIds ? &f_.out.ids[size_t(j) * w] : nullptr;
            for (int i = tile_.x0; i < tile_.x1;) {
                const std::uint32_t id = rowIds ? rowIds[i] : 0;
                if (id == 0) {
                    shade(i++, j);
                    continue;
                }
                int end = i + 1;
                while (end < tile_.x1 && rowIds[end] == id) ++end;
                fillSpan(i, end, j, f_.table[id - 1]);
                i = end;
            }
        }
        endReuseRun();
        const double perTick = timer_.secondsPerTick();
        for (double& ticks : totals_.seconds) ticks *= perTick;
        totals_.reuseSeconds *= perTick;
        totals_.hinted = memo_.walks.hinted;
    }

private:
    /// Ticks since the last read.
    double lap() {
        const std::uint64_t now = readTicks();
        const double dt = double(now - tick_);
        tick_ = now;
        return dt;
    }
    /// Reused pixels are timed in runs (a clock read per pixel would cost more than the
    /// copy): charges the run that just ended.
    void endReuseRun() {
        if (reusing_)
            totals_.reuseSeconds += lap();
        reusing_ = false;
    }

    /// The usual paths for pixel (i, j): reused, interpolated, slow or background, timed.
    void shade(int i, int j) {
        const size_t p = size_t(j) * f_.camera.width() + i;
        InterpFrame& out = f_.out;
        Color c;
        const bool relight =
            f_.reuse && (r_.pixels_.records[p].relight || r_.pixels_.records[p].reshade);
        if (f_.reuse && r_.reusePixel(f_.camera, i, j, &c, out.pixels[p], &f_.used[p],
                                      &reuseTouched_, totals_.rays)) {
            ++totals_.reused;
            totals_.relit += relight ? 1 : 0;
            reusing_ = true;
            out.frame.image.at(i, j) = toPixel(c);
            return;
        }
        endReuseRun();
        double build = 0.0;
        PixelRecord* rec = f_.recording ? &r_.pixels_.records[p] : nullptr;
        PixelLightPart* units = rec && f_.pixelLights <= kMaxPixelLights && f_.pixelLights > 0
                                    ? &r_.pixels_.units[p * size_t(f_.pixelLights)]
                                    : nullptr;
        c = r_.shadePixel(f_.camera, i, j, totals_.rays, out.pixels[p], &f_.used[p], &build, memo_,
                          rec, units);
        const PixelInfo& info = out.pixels[p];
        if (rec) {
            r_.pixels_.cells[p] = f_.used[p];
            rec->path = std::uint8_t(info.path);
            rec->reason = std::uint8_t(info.reason);
            rec->detail = info.detail;
            rec->dirty = false;
        }
        out.frame.image.at(i, j) = toPixel(c);
        totals_.seconds[size_t(info.path)] += lap();
        totals_.buildSeconds[size_t(info.path)] += build;
    }

    /// Pixels [i0, end) of row j, whose id names `drawn`. They share its cell, interpolant
    /// and face pair; each is interpolated at its own eye ray's coordinates, computed
    /// incrementally along the row. A pixel whose ray is not in the cell (an edge pixel GL
    /// rounded in), leads away from it, or could lie in either of two checks takes the
    /// usual paths.
    void fillSpan(int i0, int end, int j, const ReprojectedCell& drawn) {
        ++totals_.spans;
        const CoveredCell& c = drawn.covered;
        const FacePair& fp = r_.trees_[c.object]->trees[c.fp]->facePair();
        const Interpolant& in = *c.cell->payload();
        const RayCoords lo = c.cell->corner(0), hi = c.cell->corner(15);
        const Vec3& eye = f_.camera.eye();
        const double ek = eye[fp.axis], tf = fp.front - ek, tb = fp.back - ek;
        const Vec3 rowStart = f_.directions(0, j);
        double& fastTicks = totals_.seconds[size_t(PixelPath::Fast)];
        for (int i = i0; i < end; ++i) {
            const Vec3 d = rowStart + double(i) * f_.directions.dx;
            const double dk = d[fp.axis];
            if (dk * fp.sign <= 0.0) {
                fastTicks += lap();
                shade(i, j);
                continue;
            }
            const double ru = d[fp.u] / dk, rv = d[fp.v] / dk;
            const RayCoords x{std::fma(tf, ru, eye[fp.u]), std::fma(tf, rv, eye[fp.v]),
                              std::fma(tb, ru, eye[fp.u]), std::fma(tb, rv, eye[fp.v])};
            // A textured face is looked up at the ray's own (u,v), where it meets the face's
            // plane.
            const std::optional<Vec2> uv =
                inDrawnCell(drawn, lo, hi, x) ? in.uvAlong(eye, d) : std::nullopt;
            if (!uv) {
                fastTicks += lap();
                shade(i, j);
                continue;
            }
            const size_t p = size_t(j) * f_.camera.width() + i;
            PixelInfo& info = f_.out.pixels[p];
            info.path = PixelPath::Fast;
            info.object = c.object;
            info.bound = float(in.bound);
            f_.used[p] = c.cell;
            c.cell->touch(r_.frame_);  // SPEC 7: keep what this frame used
            f_.out.frame.image.at(i, j) = toPixel(in.at(lo, hi, x, *uv));
            if (f_.recording) {
                // The hit lies before the back plane: the eye segment to x's back point
                // holds the eye segment to the hit.
                Vec3 back;
                back[fp.axis] = fp.back;
                back[fp.u] = x[2];
                back[fp.v] = x[3];
                PixelRecord& rec = r_.pixels_.records[p];
                recordInterpolated(c.object, c.fp, in, back, &rec);
                rec.path = std::uint8_t(PixelPath::Fast);
                rec.dirty = false;
                r_.pixels_.cells[p] = c.cell;
            }
        }
        fastTicks += lap();
    }

    /// Whether line x lies in the drawn cell [lo, hi] and, for a face drawn as clear pieces,
    /// crosses the back plane (x[2], x[3]) inside one of them.
    static bool inDrawnCell(const ReprojectedCell& drawn, const RayCoords& lo, const RayCoords& hi,
                            const RayCoords& x) {
        for (int k = 0; k < 4; ++k)
            if (!(x[k] >= lo[k] && x[k] <= hi[k]))
                return false;
        return drawn.pieces.empty() ||
               std::any_of(drawn.pieces.begin(), drawn.pieces.end(), [&](const auto& r) {
                   return x[2] >= r[0] && x[3] >= r[1] && x[2] <= r[2] && x[3] <= r[3];
               });
    }

    InterpRenderer& r_;
    const FrameWork& f_;
    const Tile tile_;
    TileTotals& totals_;
    TileMemo memo_;
    const TickTimer timer_;
    std::uint64_t tick_;
    bool reusing_ = false;                ///< the last pixels were reused, their time not yet read
    const Cell* reuseTouched_ = nullptr;  ///< the cell the last reused pixel touched
};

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
        // Room for one light more: an added light's parts then grow in place
        // (remapPixelLights), and the room is not touched, so not backed, until then.
        pixels_.units.clear();
        if (pixelLights <= kMaxPixelLights)
            pixels_.units.reserve(size_t(w) * h *
                                  size_t(std::min(pixelLights + 1, kMaxPixelLights)));
        pixels_.units.assign(
            pixelLights <= kMaxPixelLights ? size_t(w) * h * size_t(pixelLights) : 0, {});
        pixels_.local.assign(size_t(w) * h, {});
    }
    // After an edit, with the camera where it was (the studio's slider), the pixels the edit
    // reached are traced rather than interpolants built for them: also when the edit left
    // no pixel to reuse (a light moved).
    buildsAllowed_ = !(recording && (reuse || (editedSinceFrame_ && sameCameraAsCache(camera))));
    if (buildsAllowed_ && samplesStale_)
        dropStaleSamples();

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

    // The tiles: fast spans where the id buffer names a cell, the usual paths elsewhere.
    FrameVector<const Cell*> used(size_t(w) * h, nullptr);
    const FrameWork work{
        camera, EyeDirections(camera), table, !out.ids.empty(), reuse, recording, pixelLights, out,
        used};
    std::vector<TileTotals> totals(tiles);
    tracer_->setCancel(cancel);
    forEachTile(w, h, options, observer, cancel,
                [&](const Tile& t) { TileWork(*this, work, t, totals[t.index]).run(); });
    tracer_->setCancel(nullptr);
    for (const TileTotals& t : totals) {
        out.frame.rays += t.rays;
        for (size_t p = 0; p < t.seconds.size(); ++p) out.pathSeconds[p] += t.seconds[p];
        for (size_t p = 0; p < t.buildSeconds.size(); ++p) out.buildSeconds[p] += t.buildSeconds[p];
        out.reprojection.spans += t.spans;
        out.hintedWalks += t.hinted;
        out.reusedPixels += t.reused;
        out.relitPixels += t.relit;
        out.reuseSeconds += t.reuseSeconds;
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
            pixels_.eye = camera.eye();
            pixels_.d00 = work.directions.d00;
            pixels_.dx = work.directions.dx;
            pixels_.dy = work.directions.dy;
            pixels_.image = out.frame.image;
        }
    }
    arenaExecute(after, [&] { rememberCoveredCells(used, out); });
    if ((out.treesCutShort = tracer_->truncated()))
        forgetEverything("a cancelled frame cut ray trees short");
    // Between frames, no walker running: measure the cache and sweep it if over the cap.
    // The cells just used were touched this frame, so lastCells_ stays valid.
    out.memory = finishFrame();
    out.frame.wallMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return out;
}

void InterpRenderer::forgetEverything(const std::string& why) {
    // As an edit that changed every object (applyEdit), onto the same scene: every tree,
    // interpolant, sample and pixel record goes, and the next frame builds afresh.
    SceneChange change;
    change.everything = why;
    change.objectMap.assign(trees_.size(), -1);
    change.shadingChanged.assign(trees_.size(), true);
    change.diffuseOnly.assign(trees_.size(), false);
    change.localOnly.assign(trees_.size(), false);
    change.materialMap.resize(scene_->materials().size());
    std::iota(change.materialMap.begin(), change.materialMap.end(), 0);
    change.lights.assign(scene_->lights().size(), SceneChange::LightChange::None);
    change.lightMap.resize(scene_->lights().size());
    std::iota(change.lightMap.begin(), change.lightMap.end(), 0);
    change.textureMap.resize(scene_->textures().size());
    std::iota(change.textureMap.begin(), change.textureMap.end(), 0);
    applyEdit(*scene_, change);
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
