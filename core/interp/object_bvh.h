// SPDX-License-Identifier: MIT
//
// A bounding volume hierarchy over the objects' bounding boxes, for shaft culling (SPEC
// 4.1 and 5): which objects other than the cell's own may block a shaft. Answers are
// exactly those of testing every object's cover against the shaft, in a deterministic
// order, because a shaft's box test is monotone (a box that contains a reported box is
// reported). An object's cover is its box, or for a CSG object the boxes of its parts
// (CsgTree::coverBoxes): a shaft through the gaps of a sculpture's box misses it.
//
// Built by a small binned-SAH builder of our own rather than Embree's rtcBuildBVH. Three
// reasons: rtcBuildBVH takes float boxes, so every node would need outward rounding before
// the double-precision shaft tests; its parallel build gives no promise that the tree is
// the same from run to run, which would make the box-test statistics depend on thread
// count; and the builder's callbacks would still have to produce our own node layout, with
// each subtree's smallest object index (which lets firstBlocker skip subtrees). Object
// counts are small (one per object, not per triangle), so a serial build is cheap.
//
// Immutable after construction: any number of threads may query at once.
#pragma once

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "geometry/ray.h"
#include "interp/shaft.h"

namespace irt {

class Scene;

class ObjectBvh {
public:
    /// No objects: every query finds nothing.
    ObjectBvh() = default;
    /// Object i has bounds[i]. Empty boxes are never candidates.
    explicit ObjectBvh(std::span<const Bounds3> bounds);
    /// The scene's objects, each box padded outward by 1e-9 of its coordinates' magnitude
    /// so that hit points rounded just outside an object's exact bounds still count; a CSG
    /// object is covered by its parts' boxes, padded the same way.
    explicit ObjectBvh(const Scene& scene);

    /// The lowest object index whose cover the shaft may intersect, skipping the objects
    /// in excluded (the cell's own object, and a bundle's target); −1 if there is none.
    /// Adds the number of box tests made to *boxTests when given.
    int firstBlocker(const Shaft& shaft, std::span<const int> excluded,
                     std::uint64_t* boxTests = nullptr) const;

    /// Calls f(object) for each object whose cover the shaft may intersect, in a fixed
    /// order (depth first; the same for every run and thread count, but not sorted). If f
    /// returns bool, false stops the walk.
    template <typename F>
    void forEachCandidate(const Shaft& shaft, F&& f, std::uint64_t* boxTests = nullptr) const;

    int objectCount() const { return static_cast<int>(bounds_.size()); }
    /// The boxes the queries test (padded, for the Scene constructor).
    const Bounds3& objectBounds(int object) const { return bounds_[object]; }
    /// Boxes whose union holds the object (padded): its parts' for a CSG object built from
    /// a Scene, else the one box of objectBounds().
    std::span<const Bounds3> objectCover(int object) const;
    int nodeCount() const { return static_cast<int>(nodes_.size()); }
    /// Longest path from the root to a leaf, in nodes.
    int depth() const { return depth_; }

private:
    /// Interior nodes keep their first child right after them (pbrt's linear layout).
    struct Node {
        Bounds3 bounds;
        int minObject = 0;  ///< smallest object index in the subtree
        int offset = 0;     ///< leaf: first entry in order_; interior: second child
        int count = 0;      ///< leaf: number of objects; interior: 0
    };

    /// Enough for the depth the builder allows (see build()).
    static constexpr int kStackSize = 128;

    int build(std::vector<int>& order, int begin, int end, int depth);
    /// Whether the shaft may meet one of the object's cover boxes, its box having passed;
    /// counts the box tests in *tests.
    bool coverMayMeet(const Shaft& shaft, int object, std::uint64_t* tests) const;
    /// Whether the shaft may meet `object` of `leaf`, the leaf's box having passed; counts
    /// the box tests in *tests.
    bool leafObjectMayMeet(const Shaft& shaft, const Node& leaf, int object,
                           std::uint64_t* tests) const {
        // A one-object leaf's box is the object's box: already tested.
        if (leaf.count > 1) {
            ++*tests;
            if (!shaft.mayIntersect(bounds_[object]))
                return false;
        }
        return coverMayMeet(shaft, object, tests);
    }

    std::vector<Bounds3> bounds_;
    std::vector<Node> nodes_;
    std::vector<int> order_;
    /// Cover boxes of the objects with more than one (CSG): object i's are
    /// covers_[coverBegin_[i], coverBegin_[i + 1]); empty for the span constructor.
    std::vector<Bounds3> covers_;
    std::vector<int> coverBegin_;
    int depth_ = 0;
};

template <typename F>
void ObjectBvh::forEachCandidate(const Shaft& shaft, F&& f, std::uint64_t* boxTests) const {
    if (nodes_.empty())
        return;
    std::uint64_t tests = 0;
    int stack[kStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        ++tests;
        if (!shaft.mayIntersect(node.bounds))
            continue;
        if (node.count == 0) {
            stack[top++] = node.offset;
            stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
            continue;
        }
        for (int k = node.offset; k < node.offset + node.count; ++k) {
            const int object = order_[k];
            if (!leafObjectMayMeet(shaft, node, object, &tests))
                continue;
            if constexpr (std::is_same_v<std::invoke_result_t<F&, int>, bool>) {
                if (!f(object)) {
                    if (boxTests)
                        *boxTests += tests;
                    return;
                }
            } else {
                f(object);
            }
        }
    }
    if (boxTests)
        *boxTests += tests;
}

}  // namespace irt
