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
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "interp/interpolant.h"
#include "interp/object_bvh.h"
#include "interp/ray_tree.h"
#include "interp/tree_bound.h"
#include "linetree/lattice_cache.h"
#include "linetree/linetree.h"
#include "render/renderer.h"

namespace irt {

struct InterpOptions {
    double epsilon = 0.1;
    double minPixels = 12.0;  ///< cost model: build only cells expected to cover this many
    /// UNSAFE, for the demonstration of SPEC 4.2 only: skip the nonlinearity test, so
    /// interpolants may exceed ε where radiance is nonlinear.
    bool unsafeSkipNonlinearity = false;
};

/// Per-pixel detail of an interp frame, for the debug views and the verify statistics.
struct PixelInfo {
    PixelPath path = PixelPath::Background;
    SlowReason reason = SlowReason::None;
    const char* detail = nullptr;  ///< the failing interpolant's finer reason (static)
    float bound = 0.0f;            ///< the interpolant's error bound (interpolated pixels)
    int object = -1;
};

struct InterpFrame {
    FrameResult frame;              ///< the image, eye/shadow/secondary rays, wall time
    std::vector<PixelInfo> pixels;  ///< row-major
    std::array<std::uint64_t, size_t(PixelPath::Count)> paths{};
    std::array<std::uint64_t, size_t(SlowReason::Count)> reasons{};
    std::map<std::string, std::uint64_t> details;  ///< slow pixels by finer reason
    std::uint64_t sampleRays = 0;  ///< extremal rays traced this frame (unique samples)
    /// Thread time spent in the pixels of each path, builds included (the paper's Table I).
    std::array<double, size_t(PixelPath::Count)> pathSeconds{};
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
    InterpTotals totals() const;
    const InterpOptions& options() const { return options_; }
    /// Calls f for every leaf cell of `object`'s six linetrees (the studio's linetree view):
    /// its face pair, the cell's box lo..hi in ray coordinates, and whether it holds a valid
    /// interpolant. Safe while another thread renders (Linetree::forEachLeaf).
    void forEachLeafCell(
        int object, const std::function<void(int facePair, const FacePair&, const RayCoords& lo,
                                             const RayCoords& hi, bool validInterpolant)>& f) const;

private:
    struct ObjectTrees;
    using Tree = Linetree<Interpolant>;
    using Cell = Tree::Cell;

    /// One pixel: its radiance and what happened.
    Color shadePixel(const Camera& camera, int i, int j, RayCounts& counts, PixelInfo& info);
    /// The cell's interpolant, built and installed if it has none.
    const Interpolant& interpolant(int object, ObjectTrees& trees, int fp, Cell& cell,
                                   RayCounts& counts);
    std::unique_ptr<Interpolant> build(int object, ObjectTrees& trees, int fp, const Cell& cell,
                                       RayCounts& counts, int* asked);
    const Sample& sample(int object, ObjectTrees& trees, int fp, const LatticeKey& key,
                         RayCounts& counts);
    void validate(int object, int fp, const Cell& cell, const std::array<const Sample*, 16>& s,
                  Interpolant& out) const;

    const Scene& scene_;
    InterpOptions options_;
    WhittedTracer tracer_;
    ObjectBvh bvh_;
    TreeBounder bounder_;  ///< SPEC 4 over bvh_; immutable, shared by every thread
    RayTreeTable rayTrees_;
    std::vector<std::unique_ptr<ObjectTrees>> trees_;  ///< one per scene object
    std::atomic<std::uint64_t> built_{0}, valid_{0}, traced_{0}, lookups_{0};
};

}  // namespace irt
