// SPDX-License-Identifier: MIT
//
// The interpolant renderer (SPEC 3): every pixel takes the interpolate path (trace the eye
// ray to find the object o, walk o's linetree to the cell holding the ray, interpolate its
// 16 samples) or the slow path (no valid interpolant: build one if the cost model says the
// cell is worth it; if it is invalid, subdivide and try the child, else shade the pixel
// with the base ray tracer). An interpolant is valid only when the error-bounding
// machinery of SPEC 4 proves |interpolated − base| ≤ ε·max(L_base, τ) for every ray of its
// cell; anything it cannot bound makes the cell invalid.
//
// Threads and determinism. A pixel's result is a pure function of the scene, the camera
// and ε: cells, samples and interpolants are deterministic functions of their lattice
// position, and a pixel descends from the root deciding each step from the cell alone,
// never from what other pixels did first. So the image is the same for any thread count.
// Shared structures: each object's linetrees (lock-free, interp/../linetree/linetree.h),
// their sample caches (concurrent hash maps, one compute per key) and the ray-tree table
// (sharded locks). Counters are relaxed atomics or per-tile values summed in tile order.
//
// Memory (SPEC 7). Cell blocks, interpolants and sample-map nodes come from block pools, so
// their bytes are exact (memory()). Each frame stamps the cells its pixels walk and the
// samples its builds ask for. With InterpOptions::memoryLimitBytes set, the end of render()
// (after the walkers are done, before render returns) sweeps when the live bytes exceed
// the cap: first the samples no build asked for in evictAge frames (and the ray trees only they
// pointed to: the table is compacted), then a clock over the cell blocks (in tree order,
// children first, so eviction is deterministic) that drops the interpolants of leaves untouched
// for evictAge frames and frees a block whose cells are all such leaves (its parent becomes a
// leaf, and goes the same way later). If that is not enough, the same again for age 1: whatever
// the frame just rendered did not touch. Everything is rebuilt on demand,
// bit for bit the same (cells and interpolants are functions of their lattice position). Eviction
// must not overlap any other call on the renderer (forEachLeafCell included).
//
// Fast path (SPEC 5). With an id rasterizer (setIdRasterizer), each frame first reprojects
// the cells that covered pixels in the last frame (interp/reprojection.h: clipped back
// faces, adaptive shaft culling, the GL id buffer); a pixel whose id names a cell, and
// whose own eye ray lies in that cell and travels into it, takes the cell's interpolant at
// its exact ray coordinates, scanline span by span, without tracing a ray. Whether a pixel
// is fast depends on the last frame's cells (a deterministic set, sorted by lattice
// position, so ids are the same for any thread count) and on this camera only.
// render() is not reentrant: the last frame's cells and the rasterizer belong to the thread
// calling it, outside the tile loop; the workers only read the id buffer and the cell table
// of the frame and write their own pixels.
#pragma once

#include <array>
#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <oneapi/tbb/concurrent_vector.h>

#include "edit/scene_change.h"
#include "gl/id_buffer.h"
#include "image/image.h"
#include "interp/interpolant.h"
#include "interp/object_bvh.h"
#include "interp/pixel_record.h"
#include "interp/ray_tree.h"
#include "interp/tree_bound.h"
#include "linetree/lattice_cache.h"
#include "linetree/linetree.h"
#include "memory/block_pool.h"
#include "memory/node_arena.h"
#include "render/renderer.h"

namespace irt {

struct InterpOptions {
    double epsilon = 0.1;
    /// The cost model (SPEC 6): build an interpolant only for a cell expected to cover this
    /// many pixels. The paper's 12 was its build's cost in rays. A build here costs about 40
    /// pixels' tracing (25 µs against 0.6 µs, museum walk), and fewer than one build in five
    /// comes out valid, so a valid interpolant costs about 200 pixels' tracing. On the museum
    /// walk 200 ran 4–9% faster than 48 after frame 1, and the edit benchmark was as fast or
    /// faster on every edit (bench/RESULTS.md, "The cost model's threshold, again").
    double minPixels = 200.0;
    /// The paper's threshold: the tests of the bound use it, as their images are small.
    static constexpr double kPaperMinPixels = 12.0;
    /// UNSAFE, for the demonstration of SPEC 4.2 only: skip the nonlinearity test, so
    /// interpolants may exceed ε where radiance is nonlinear.
    bool unsafeSkipNonlinearity = false;
    /// The cache's cap in bytes (SPEC 7); 0: no cap, nothing is ever evicted.
    std::size_t memoryLimitBytes = 0;
    /// Eviction takes first what no frame touched in the last evictAge frames (≥ 1), then,
    /// if the cache is still over the cap, whatever the frame just rendered did not touch
    /// (that frame's own cells are always kept).
    int evictAge = 2;
    /// Fast path: also reproject cells whose face pair's planes the eye is between, after a
    /// second shaft test (interp/reprojection.h, behindEye). False: SPEC 5's eyes outside
    /// the front face only.
    bool reprojectBetweenPlanes = true;
    /// Fast path: a cell's shaft ends at its hit plane (interp/reprojection.h, CullSection).
    /// False: SPEC 5's shaft to the clipped back face.
    bool reprojectToHitPlane = true;
    /// Fast path: how many times a cell's face whose shaft is blocked may be halved to keep
    /// its clear parts (0: a blocked cell is not reprojected at all).
    int reprojectPieceDepth = 2;
    /// Editing (SPEC 8): a light colour edit re-weights the per-light parts of the stored
    /// samples and bounds instead of dropping the interpolants that see the light.
    bool reweightLights = true;
    /// Editing (SPEC 8, beyond the paper): keep each pixel's radiance and what it depends on
    /// (its eye ray's hit, the lights lit and blocked there, its interpolant), so that a
    /// frame after an edit from the same camera re-renders only the pixels the edit can
    /// reach. Costs about 100 bytes a pixel and 16 more per light (interp_pixels.cpp); off for
    /// walkthroughs, where the camera moves.
    bool reusePixels = false;
};

/// What InterpRenderer::applyEdit did (SPEC 8).
struct EditStats {
    std::string kind;         ///< SceneChange::kind()
    double findMs = 0.0;      ///< finding the affected interpolants
    double applyMs = 0.0;     ///< all of applyEdit: finding, dropping, re-weighting, rebuilding
    std::uint64_t alive = 0;  ///< valid interpolants before the edit
    std::uint64_t invalidated = 0;    ///< of those, dropped (to be rebuilt when a pixel needs them)
    std::uint64_t reweighted = 0;     ///< of those, kept by re-weighting their per-light parts
    std::uint64_t retinted = 0;       ///< of those, kept by bounding them for a new ρ_d
    std::uint64_t segmentTests = 0;   ///< segment shafts tested against the changed regions
    std::uint64_t treesDropped = 0;   ///< linetrees of changed or deleted objects
    std::uint64_t lastCellsKept = 0;  ///< of the last frame's cells, kept for reprojection
    std::uint64_t pixelsKept = 0;     ///< reusePixels: of the last frame's pixels, still exact
    double pixelsMs = 0.0;            ///< reusePixels: testing the last frame's pixels
    bool reset = false;               ///< no interpolant could be kept (SceneChange::everything)
};

/// Bytes of one kind of cache memory: reserved from the system (whole slabs, exact), and
/// the part of it in use.
struct MemoryKindBytes {
    std::size_t live = 0;
    std::size_t reserved = 0;
    std::size_t free() const { return reserved - live; }
};

/// The interp cache's memory by kind. cells: 16- and 4-cell blocks; interpolants: their
/// slots plus the textured parts and light splits (on the heap); samples: the unique-ray maps'
/// nodes, bucket arrays and occluder lists; rayTrees: the hash-consed table (arena chunks
/// and hash sets, exact; compacted when samples are evicted); dependencies: what valid
/// interpolants record for editing (SPEC 8) and the segment tree over it (heap, exact capacities).
struct CacheMemory {
    MemoryKindBytes cells, interpolants, samples, rayTrees, dependencies;
    std::size_t live() const {
        return cells.live + interpolants.live + samples.live + rayTrees.live + dependencies.live;
    }
    std::size_t reserved() const {
        return cells.reserved + interpolants.reserved + samples.reserved + rayTrees.reserved +
               dependencies.reserved;
    }
};

/// What the cache did at the end of one frame.
struct MemoryFrameStats {
    CacheMemory after;         ///< after the sweep
    std::size_t peakLive = 0;  ///< live bytes before the sweep (the frame's high-water)
    std::size_t limit = 0;     ///< the cap (0: none)
    bool swept = false;        ///< whether usage was over the cap
    std::uint64_t evictedCells = 0;
    std::uint64_t evictedInterpolants = 0;
    std::uint64_t evictedSamples = 0;
    std::uint64_t freedRayTrees = 0;  ///< ray trees only evicted samples pointed to
    /// The age the sweep went down to: InterpOptions::evictAge, or 1 (whatever the frame
    /// just rendered did not touch) when the cap could not be met otherwise; 0: no sweep.
    std::uint32_t sweptToAge = 0;
    double sweepMs = 0.0;  ///< the sweep's time: measuring and evicting, not the indexing
};

/// A walk of the cache's trees, for checking memory() against what is really there.
struct CacheCensus {
    std::size_t blocks16 = 0, blocks4 = 0, payloads = 0, textured = 0;
    std::size_t splitBytes = 0;        ///< the payloads' light splits (LightSplit::bytes)
    std::size_t cellBytes = 0;         ///< blocks × their cells × sizeof(cell)
    std::size_t interpolantBytes = 0;  ///< payloads × sizeof(Interpolant) + textured, splits
};

/// Per-pixel detail of an interp frame, for the debug views and the verify statistics.
struct PixelInfo {
    PixelPath path = PixelPath::Background;
    SlowReason reason = SlowReason::None;
    const char* detail = nullptr;  ///< the failing interpolant's finer reason (static)
    float bound = 0.0f;            ///< the interpolant's error bound (interpolated pixels)
    int object = -1;
};

/// What the reprojection of one frame did (SPEC 5).
struct ReprojectionStats {
    bool available = false;              ///< an id rasterizer was set and worked
    std::uint64_t lastCells = 0;         ///< cells that covered pixels in the last frame
    std::uint64_t faces = 0;             ///< of those, with the eye placed to reproject them
    std::uint64_t behindCulled = 0;      ///< faces whose own object may lie behind the eye
    std::uint64_t shaftCulls = 0;        ///< shafts tested by adaptive culling
    std::uint64_t boxTests = 0;          ///< object-BVH box tests inside them
    std::uint64_t culledCells = 0;       ///< faces another object may hide: not drawn whole
    std::uint64_t pieces = 0;            ///< clear pieces of those faces, drawn instead
    std::uint64_t reprojectedCells = 0;  ///< faces drawn into the id buffer (in view)
    std::uint64_t idPixels = 0;          ///< pixels the id buffer covers
    std::uint64_t spans = 0;             ///< scanline spans of one id (within a tile)
    double idBufferSeconds = 0.0;        ///< of the reprojection, the GL draw and read-back
    std::string failure;                 ///< why the rasterizer stopped working, if it did
};

struct InterpFrame {
    FrameResult frame;              ///< the image, eye/shadow/secondary rays, wall time
    FrameVector<PixelInfo> pixels;  ///< row-major
    std::array<std::uint64_t, size_t(PixelPath::Count)> paths{};
    std::array<std::uint64_t, size_t(SlowReason::Count)> reasons{};
    std::map<std::string, std::uint64_t> details;  ///< slow pixels by finer reason
    std::uint64_t sampleRays = 0;  ///< extremal rays traced this frame (unique samples)
    /// Pixels whose linetree walk started at a cell an earlier walk of the tile ended in
    /// (interp_renderer.cpp, WalkHints), not at the root.
    std::uint64_t hintedWalks = 0;
    /// Thread time spent in the pixels of each path, builds included (the paper's Table I);
    /// the fast path's is the span fill.
    std::array<double, size_t(PixelPath::Count)> pathSeconds{};
    MemoryFrameStats memory;  ///< the cache after this frame
    /// Of pathSeconds, the thread time spent building interpolants, by the pixel's path.
    std::array<double, size_t(PixelPath::Count)> buildSeconds{};
    double reprojectSeconds = 0.0;  ///< wall time of the reprojection, id buffer included
    ReprojectionStats reprojection;
    /// The id buffer, row-major: 0 or 1 + the index of a reprojected cell; empty when the
    /// frame had no reprojection.
    IdImage ids;
    /// InterpOptions::reusePixels: pixels taken from the last frame (same camera, not
    /// reached by the edits since); each keeps its path in `pixels` and `paths`.
    std::uint64_t reusedPixels = 0;
    /// Of those, Local pixels shaded again at their kept hit (InterpRenderer::relightPixel):
    /// for a moved or added light, a shadow ray each; for a material's new specular colour or
    /// roughness, none.
    std::uint64_t relitPixels = 0;
    double reuseSeconds = 0.0;  ///< thread time spent taking them (not in pathSeconds)
    /// The frame's cancel cut ray trees short (WhittedTracer::truncated), so every
    /// interpolant, sample and pixel record was dropped after it (forgetEverything).
    bool treesCutShort = false;
};

/// Totals since the renderer was made (interpolants live across frames).
struct InterpTotals {
    std::uint64_t interpolantsBuilt = 0;
    std::uint64_t interpolantsValid = 0;
    std::uint64_t sampleLookups = 0;  ///< corners asked for by builds (at most 16 each)
    std::uint64_t samplesTraced = 0;  ///< unique extremal rays traced
    std::size_t linetreeBytes = 0;    ///< cells and interpolants
    std::size_t sampleBytes = 0;      ///< unique-ray caches
    std::size_t rayTreeBytes = 0;     ///< hash-consed ray trees
    std::size_t rayTrees = 0;
    std::size_t cells = 0;
};

class InterpRenderer {
public:
    InterpRenderer(const Scene& scene, const InterpOptions& options);
    ~InterpRenderer();

    InterpFrame render(const Camera& camera, const RenderOptions& options,
                       RenderObserver* observer = nullptr, const CancelToken* cancel = nullptr);
    /// Moves the renderer onto `scene`, the scene after an edit (SPEC 8), keeping every
    /// interpolant that `change` (diffScenes of the two) provably leaves as it was: valid
    /// interpolants record the objects of their ray trees, the lights they see and the
    /// shafts their bound proved clear (interp/segment_tree.h), and an interpolant is
    /// dropped when its ray trees name a changed object or a changed material's object,
    /// when one of its shafts may meet a changed region, or when it sees a light whose
    /// colour changed (unless re-weighted). The linetrees of changed objects go whole; the
    /// sample caches and ray trees are dropped (a sample of an invalid cell proved nothing),
    /// as are the last frame's cells that lost their interpolant. `scene` must outlive the
    /// renderer (or the next applyEdit); the old scene may go once this returns. Between
    /// frames only, like render().
    EditStats applyEdit(const Scene& scene, const SceneChange& change);
    /// Enables the fast path (SPEC 5) through `rasterizer` (null disables it). The next
    /// frame reprojects the cells of the last one.
    void setIdRasterizer(std::unique_ptr<IdRasterizer> rasterizer);
    bool hasFastPath() const { return rasterizer_ != nullptr; }
    InterpTotals totals() const;
    const InterpOptions& options() const { return options_; }
    /// Turns the pixel cache (InterpOptions::reusePixels) on or off; off frees it. Between
    /// frames only, like render().
    void setReusePixels(bool on);
    /// The cache's bytes by kind, exact between frames.
    CacheMemory memory() const;
    /// Walks every tree and counts blocks and payloads (slow; for tests).
    CacheCensus census() const;
    /// The number of frames rendered.
    std::uint32_t frame() const { return frame_; }
    /// Calls f for every leaf cell of `object`'s six linetrees (the studio's linetree view):
    /// its face pair, the cell's box lo..hi in ray coordinates, and whether it holds a valid
    /// interpolant. Safe while another thread renders without a memory cap (the walk is
    /// lock-free, Linetree::forEachLeaf); with a cap, the sweep at the end of render() frees
    /// cells, so a caller on another thread must not overlap render() (the studio holds a
    /// lock around both).
    void forEachLeafCell(
        int object, const std::function<void(int facePair, const FacePair&, const RayCoords& lo,
                                             const RayCoords& hi, bool validInterpolant)>& f) const;

private:
    /// Returns an interpolant to the renderer's pool.
    struct InterpolantDelete {
        InterpRenderer* renderer = nullptr;
        void operator()(Interpolant* p) const;
    };
    using Tree = Linetree<Interpolant, InterpolantDelete>;
    using Cell = Tree::Cell;
    /// The six linetrees of one object and their unique-ray caches.
    struct ObjectTrees {
        std::array<std::unique_ptr<Tree>, 6> trees;
        std::array<std::unique_ptr<LatticeCache<Sample>>, 6> samples;
        /// samples[fp] is in listedSamples_ (set by the build that lists it).
        std::array<std::atomic<bool>, 6> listed{};
    };
    /// A unique-ray cache that may hold samples.
    struct ListedSamples {
        ObjectTrees* trees = nullptr;
        int fp = 0;
        LatticeCache<Sample>& cache() const { return *trees->samples[size_t(fp)]; }
    };

    /// What a valid interpolant's radiance depends on (SPEC 8): entry i belongs to the
    /// interpolant whose `dependency` is i + 1.
    struct Dependency {
        Cell* cell = nullptr;
        int object = 0, fp = 0;
        std::vector<int> objects;          ///< the objects of its ray tree (sorted, unique)
        std::vector<int> lights;           ///< the lights lit at some node of it (sorted)
        std::vector<RaySegment> segments;  ///< the shafts its bound relies on
        /// Its object is hit once in its ray tree, at the root: an edit of the root's ρ_d
        /// reaches the radiance only through the root's diffuse term.
        bool rootObjectOnce = false;
        /// A ray of its tree leaves the scene: its radiance holds the background colour.
        bool seesBackground = false;
        std::uint32_t generation = 0;  ///< bumped when the entry is released
        bool alive = false;
        std::size_t heapBytes() const;
    };
    /// Pixel (i, j) summed again from its record under `scene`'s colours and ambient
    /// (recordedRadiance), written to the image. False, and nothing written, for a Tree pixel
    /// that the colours take far below the size its rest was made at (keptWithin): the pixel
    /// is to be rendered again.
    bool resumPixel(const Scene& scene, const PixelRecord& r, const PixelLightPart* parts,
                    int lights, int i, int j);
    /// The last frame's pixels and the camera they were rendered from.
    struct PixelCache {
        bool valid = false;
        int width = 0, height = 0;
        Vec3 eye{0.0}, d00{0.0}, dx{0.0}, dy{0.0};
        std::vector<PixelRecord> records;
        std::vector<const Cell*> cells;     ///< Interpolated pixels' cells
        FrameVector<PixelLightPart> units;  ///< Local, Tree: per pixel × light
        std::vector<LocalHit> local;        ///< Local: the hit
        /// Tree pixels' trees. A pixel keeps its slot while the camera stays: slots are
        /// added while tiles run (stable addresses), and cleared with the records.
        tbb::concurrent_vector<PixelTree> trees;
        int lights = 0;
        Image image;
        std::size_t bytes() const;
    };
    /// Drops every sample of `cache`, keeping the byte count.
    void evictSamples(LatticeCache<Sample>& cache);
    /// Between frames: takes the caches that are empty now off listedSamples_ (a cache must
    /// be empty, and so unlisted, before its trees are destroyed).
    void unlistSamples();
    /// Drops every sample and ray tree after an edit (before the next frame that builds).
    void dropStaleSamples();
    /// Moves the ray trees that samples still point to into a fresh table and drops the old
    /// one (no walker running); returns how many trees were freed.
    std::size_t compactRayTrees();
    /// Whether the cache holds this camera's pixels.
    bool pixelCacheMatches(const Camera& camera) const;
    /// Whether the camera is the one the cache's last complete frame was rendered from.
    bool sameCameraAsCache(const Camera& camera) const;
    /// applyEdit's part for the pixel cache: marks what the change may reach, refreshes Local
    /// pixels for light colours, remaps object indices; returns the pixels still exact.
    std::uint64_t invalidatePixels(const SceneChange& change, const Scene& scene);

    /// Registers a valid interpolant's dependencies; returns its `dependency` value.
    std::uint32_t registerDependency(Dependency d);
    /// Called when the interpolant holding entry `dependency` − 1 is destroyed.
    void releaseDependency(std::uint32_t dependency);
    /// Between frames: puts the entries registered since the last call into the segment tree.
    void indexDependencies();
    /// A fresh ObjectTrees for `object` of the current scene.
    std::unique_ptr<ObjectTrees> makeTrees(const SceneObject& object);
    /// Re-weights `in` for the light colours of `scene` (was: of scene_); false when its
    /// bound no longer holds. Like retint, a false leaves `in` half-changed: the caller
    /// drops it.
    bool reweight(Interpolant& in, const Scene& scene) const;
    /// reweight() for a textured `in`: its samples' W and S, and their bounds' parts.
    bool reweightTextured(Interpolant& in, const Scene& scene) const;
    /// Moves textured `in` to its root material's new ρ_d (its diffuse colour and texture in
    /// `scene`, old material → new by `change`): the texture is looked up after
    /// interpolation and W and S do not depend on ρ_d, so only the bound is redone; false
    /// when it no longer holds, or the material lost its texture.
    bool retint(Interpolant& in, const Scene& scene, const SceneChange& change) const;
    /// Bounds textured `in` again from its TextureBoundParts, texture and tint; false when
    /// the bound fails or no longer holds.
    bool boundTextured(Interpolant& in) const;

    /// Drops every tree, interpolant, sample and pixel record (as an edit that changed every
    /// object, onto the same scene). After a frame whose cancel cut ray trees short
    /// (WhittedTracer::truncated): what it built may hold radiance that is not base's.
    void forgetEverything(const std::string& why);
    /// Starts a frame: advances the stamp that cells and samples are touched with.
    void beginFrame();
    /// Ends a frame (no walker running): measures the cache and sweeps it if over the cap.
    MemoryFrameStats finishFrame();
    /// Live bytes of cells and interpolants (cheap: atomics only).
    std::size_t cellAndInterpolantLiveBytes() const;
    /// The unique-ray maps' bucket arrays and the samples' heap lists (exact).
    std::size_t sampleHeapBytes() const;
    /// Dependency entries, the segment tree and the pixel cache (memory().dependencies).
    std::size_t dependencyLiveBytes() const;

    /// A cell that covered pixels in the last frame (interpolated or fast).
    struct CoveredCell {
        int object = 0;
        int fp = 0;
        const Cell* cell = nullptr;
    };
    /// A cell drawn into the id buffer: whole, or as the clear pieces of a face whose shaft
    /// was blocked. A piece's pixels are fast only if their eye rays cross the back plane
    /// inside it, tested in double: GL may round a pixel centre on a piece's edge in, and
    /// beside a clear piece lies a blocked one.
    struct ReprojectedCell {
        CoveredCell covered;
        /// Back-plane rectangles (u0, v0, u1, v1) of the clear pieces; empty: drawn whole.
        std::vector<std::array<double, 4>> pieces;
    };

    /// What one tile's pixels remember for the next: the cost model's footprints (a pure
    /// function of cell and camera) and where the last walks down the linetrees ended.
    struct TileMemo;
    struct WalkHints;

    /// One frame's tiles (interp_renderer.cpp): what they read, what each adds up, and the
    /// work of one tile on one worker.
    struct FrameWork;
    struct TileTotals;
    class TileWork;

    /// One pixel: its radiance and what happened; *used = the cell interpolated (or null),
    /// *buildSeconds += the time spent building interpolants.
    Color shadePixel(const Camera& camera, int i, int j, RayCounts& counts, PixelInfo& info,
                     const Cell** used, double* buildSeconds, TileMemo& memo, PixelRecord* record,
                     PixelLightPart* recordUnits);
    /// Fills a pixel record from a traced pixel (units: its light parts).
    void recordTraced(const ShadeRecord& sr, const Hit& hit, const Color& radiance,
                      PixelRecord* record, PixelLightPart* units);
    /// Fills a pixel record from an interpolated pixel (p: its hit, or a point past it).
    static void recordInterpolated(int object, int fp, const Interpolant& in, const Vec3& p,
                                   PixelRecord* record);
    /// Takes pixel p = (i, j) from the last frame if it is still exact (or re-interpolates
    /// it after a re-weighting, or shades the lights that moved since: relightPixel); false:
    /// it must be rendered. `touched` is the cell the tile last touched (SPEC 7) for a
    /// reused pixel, the tile's own: a neighbour in another tile is another thread's to
    /// write. Rays traced go to `counts`.
    bool reusePixel(const Camera& camera, int i, int j, Color* radiance, PixelInfo& info,
                    const Cell** used, const Cell** touched, RayCounts& counts);
    /// A Local pixel whose record names lights that moved (PixelRecord::relight): shades
    /// those lights at its kept hit (a shadow ray each, no eye ray), keeping the others'
    /// parts. One whose material changed in its local shading (PixelRecord::reshade):
    /// takes its new ρ_d and shades its lit lights again there, with no ray. False when its
    /// material is not recorded.
    bool relightPixel(const Camera& camera, int i, int j, Color* radiance, RayCounts& counts);
    /// After an edit that added or removed lights (or reordered them): moves each kept
    /// record's light bits and parts to the new lights' indices, marks the added lights for
    /// relightPixel and sums the others with their new colours (invalidatePixels).
    void remapPixelLights(const SceneChange& change, const Scene& scene);
    /// Reprojects lastCells_ for `camera`: fills out.ids, out.reprojection and `table`
    /// (id − 1 → cell).
    void reproject(const Camera& camera, InterpFrame& out, std::vector<ReprojectedCell>& table);
    /// After a frame: the cells its pixels used (`used`, per pixel) become lastCells_, the
    /// next frame's to reproject; a cancelled frame keeps the last ones too.
    void rememberCoveredCells(const FrameVector<const Cell*>& used, const InterpFrame& out);
    /// The cell's interpolant, built and installed if it has none.
    const Interpolant& interpolant(int object, ObjectTrees& trees, int fp, Cell& cell,
                                   RayCounts& counts);
    Tree::PayloadPtr build(int object, ObjectTrees& trees, int fp, const Cell& cell,
                           RayCounts& counts, int* asked, Dependency* dep);
    const Sample& sample(int object, ObjectTrees& trees, int fp, const LatticeKey& key,
                         RayCounts& counts);
    void validate(int object, int fp, const Cell& cell, const std::array<const Sample*, 16>& s,
                  Interpolant& out, Dependency* dep) const;

    const Scene* scene_;  ///< changed only by applyEdit
    InterpOptions options_;
    std::optional<WhittedTracer> tracer_;
    ObjectBvh bvh_;
    std::optional<TreeBounder> bounder_;  ///< SPEC 4 over bvh_; immutable, shared by every thread
    std::unique_ptr<RayTreeTable> rayTrees_;
    // The pools outlive the trees and maps that allocate from them (declared first).
    BlockPool cells16_, cells4_, interpolantPool_;
    NodeArena sampleArena_;
    /// Heap bytes beside the pools: textured parts and light splits of interpolants; the
    /// samples' occluder and per-light lists; the dependency entries' lists.
    std::atomic<std::size_t> texturedBytes_{0}, occluderBytes_{0}, dependencyBytes_{0};
    // Dependencies (SPEC 8), declared before the trees whose interpolants release them.
    // Builds register entries and interpolants release them from any thread (a loser of an
    // install race is destroyed at once), under depsMutex_; the segment tree and the
    // entries' contents are read and changed only between frames.
    std::mutex depsMutex_;
    std::deque<Dependency> deps_;
    std::vector<std::uint32_t> freeDeps_;   ///< released entries, for reuse
    std::vector<std::uint32_t> unindexed_;  ///< registered since the last indexDependencies
    std::size_t liveDeps_ = 0;
    SegmentTree segmentTree_;
    PixelCache pixels_;  ///< InterpOptions::reusePixels; the thread calling render() owns it
    bool samplesStale_ = false;      ///< an edit left samples to drop before the next build
    bool editedSinceFrame_ = false;  ///< applyEdit changed something since the last frame
    bool buildsAllowed_ = true;      ///< false in a frame that reuses pixels (set before the tiles)
    std::uint32_t frame_ = 0;        ///< frames begun; written only between frames
    std::size_t evictedSinceCompaction_ = 0;  ///< samples evicted since compactRayTrees
    std::size_t compactedTreeBytes_ = 0;      ///< the ray-tree table's bytes after it
    std::size_t clockHand_ = 0;  ///< the tree (object·6 + face pair) the last sweep stopped in
    std::vector<std::unique_ptr<ObjectTrees>> trees_;  ///< one per scene object
    /// Every unique-ray cache that holds samples, so that a sweep need not visit the
    /// thousands of empty ones (a scene has six per object, and most hold nothing between
    /// frames). The build that inserts a cache's first sample lists it (ObjectTrees::listed
    /// makes that once); only calls between frames unlist caches, once they are empty
    /// (unlistSamples).
    tbb::concurrent_vector<ListedSamples> listedSamples_;
    std::atomic<std::uint64_t> built_{0}, valid_{0}, traced_{0}, lookups_{0};
    std::atomic<std::uint64_t> revisions_{0};   ///< the last Interpolant::revision handed out
    std::unique_ptr<IdRasterizer> rasterizer_;  ///< null: no fast path
    std::vector<CoveredCell> lastCells_;        ///< sorted by object, face pair, lattice position
};

}  // namespace irt
