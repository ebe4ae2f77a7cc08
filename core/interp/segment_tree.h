// SPDX-License-Identifier: MIT
//
// Ray segment trees (SPEC 8, after Bala, Dorsey & Teller, EGWR 1999): the world-space
// regions that a valid interpolant's radiance depends on being empty, indexed so that an
// edit finds the interpolants it may affect without looking at the others.
//
// A RaySegment is one shaft the error bound proved clear (interp/tree_bound.h): the
// segments from a cell's hit points to a light (towards a point, or swept along a
// direction), or a reflected or refracted bundle from one node's hit points to the next
// node's, or swept out of the scene. If an object moves into (or out of) one of them, the
// interpolant may be stale; if none of its segments meets the object's old or new bounds,
// and its ray trees do not name the object, its radiance is provably the same.
//
// The SegmentTree holds the segments of every registered interpolant as bounding volume
// hierarchies over their boxes. It is built in batches: each frame's new segments become a
// batch, and batches are merged like a binary counter (a batch no larger than the one
// after it absorbs it), so there are O(log n) of them and each segment is rebuilt
// O(log n) times. A query walks every batch's hierarchy and tests the segment's shaft
// itself at the leaves. Entries are never removed one by one; a query's caller skips those
// no longer alive, and compact() rebuilds from the live ones.
//
// Threads: not thread-safe. The renderer adds batches and queries between frames only.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "geometry/ray.h"

namespace irt {

struct RaySegment {
    enum class Kind : std::uint8_t {
        Between,  ///< every segment from a point of `from` to a point of `to`
        ToPoint,  ///< every segment from a point of `from` to the point to.lo
        Sweep,    ///< every ray from a point of `from` along a unit direction in the box `to`
    };
    Kind kind = Kind::Between;
    Bounds3 from, to;

    static RaySegment between(const Bounds3& a, const Bounds3& b) { return {Kind::Between, a, b}; }
    static RaySegment toPoint(const Bounds3& a, const Vec3& p) {
        return {Kind::ToPoint, a, {p, p}};
    }
    static RaySegment sweep(const Bounds3& a, const Bounds3& dirs) {
        return {Kind::Sweep, a, dirs};
    }

    /// A box holding the whole region (unbounded along a sweep's directions).
    Bounds3 bounds() const;
    /// False only when `box` certainly misses the region (Haines–Wallace shafts; a sweep is
    /// cut off past the box, where no point of it can be).
    bool mayIntersect(const Bounds3& box) const;
};

class SegmentTree {
public:
    /// One segment of one registered interpolant.
    struct Item {
        Bounds3 box;
        Vec3 centre{0.0};              ///< where the build sorts it (finite even for sweeps)
        std::uint32_t entry = 0;       ///< the interpolant's entry (the renderer's index)
        std::uint32_t segment = 0;     ///< which of the entry's segments
        std::uint32_t generation = 0;  ///< the entry's generation when added (entries are reused)
    };

    /// Adds a batch (one frame's new segments) and merges batches as the counter rule says.
    void add(std::vector<Item> items);
    /// Calls f(item) for every item whose box overlaps `box` (an entry may come up once per
    /// segment).
    void query(const Bounds3& box, const std::function<void(const Item&)>& f) const;
    /// Rebuilds one batch from the items for which keep(item) holds.
    void compact(const std::function<bool(const Item&)>& keep);
    void clear() { batches_.clear(); }

    std::size_t size() const;
    std::size_t batchCount() const { return batches_.size(); }
    std::size_t bytes() const;

private:
    struct Node {
        Bounds3 box;
        std::uint32_t first = 0;  ///< leaf: first item; inner: the left child (right = +1)
        std::uint32_t count = 0;  ///< items in a leaf; 0 for an inner node
    };
    struct Batch {
        std::vector<Item> items;
        std::vector<Node> nodes;
    };
    static Batch build(std::vector<Item> items);

    std::vector<Batch> batches_;
};

}  // namespace irt
