// SPDX-License-Identifier: MIT
#include "interp/object_bvh.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>

#include "render/scene.h"

namespace irt {
namespace {

constexpr int kBins = 16;
constexpr int kMaxLeafSize = 4;
/// Below this depth the builder splits by SAH; deeper, it splits at the median, so the
/// tree's depth stays under kSahDepth + log2(object count) + 1.
constexpr int kSahDepth = 48;

double surfaceArea(const Bounds3& b) {
    if (b.isEmpty())
        return 0.0;
    const Vec3 d = b.diagonal();
    return 2.0 * (d.x * d.y + d.y * d.z + d.z * d.x);
}

Vec3 centroid(const Bounds3& b) {
    // Clamped so that unbounded boxes still sort somewhere.
    constexpr double kBig = 1e300;
    return 0.5 * (glm::clamp(b.lo, -kBig, kBig) + glm::clamp(b.hi, -kBig, kBig));
}

}  // namespace

ObjectBvh::ObjectBvh(std::span<const Bounds3> bounds) : bounds_(bounds.begin(), bounds.end()) {
    std::vector<int> order;
    for (int i = 0; i < static_cast<int>(bounds_.size()); ++i)
        if (!bounds_[i].isEmpty())
            order.push_back(i);
    if (order.empty())
        return;
    nodes_.reserve(2 * order.size());
    build(order, 0, static_cast<int>(order.size()), 1);
    order_ = std::move(order);
}

namespace {

/// b padded outward by 1e-9 of its coordinates' magnitude (see the Scene constructor).
Bounds3 padded(Bounds3 b) {
    if (!b.isEmpty()) {
        const Vec3 mag = glm::max(glm::abs(b.lo), glm::abs(b.hi));
        const double pad = 1e-9 * std::max({mag.x, mag.y, mag.z, glm::length(b.diagonal())});
        b.lo -= pad;
        b.hi += pad;
    }
    return b;
}

}  // namespace

ObjectBvh::ObjectBvh(const Scene& scene)
    : ObjectBvh([&] {
          std::vector<Bounds3> boxes;
          boxes.reserve(scene.objects().size());
          for (const SceneObject& o : scene.objects()) boxes.push_back(padded(o.bounds()));
          return boxes;
      }()) {
    coverBegin_.assign(bounds_.size() + 1, 0);
    for (size_t i = 0; i < bounds_.size(); ++i) {
        coverBegin_[i] = static_cast<int>(covers_.size());
        const SceneObject& o = scene.objects()[i];
        if (!o.isCsg())
            continue;
        const std::vector<Bounds3> cover = std::get<CsgTree>(o.geometry).coverBoxes();
        if (cover.size() > 1)
            for (const Bounds3& b : cover) covers_.push_back(padded(b));
    }
    coverBegin_.back() = static_cast<int>(covers_.size());
}

std::span<const Bounds3> ObjectBvh::objectCover(int object) const {
    if (coverBegin_.empty() || coverBegin_[object] == coverBegin_[object + 1])
        return {&bounds_[object], 1};
    return {covers_.data() + coverBegin_[object],
            size_t(coverBegin_[object + 1] - coverBegin_[object])};
}

bool ObjectBvh::coverMayMeet(const Shaft& shaft, int object, std::uint64_t* tests) const {
    if (coverBegin_.empty())
        return true;
    const int end = coverBegin_[object + 1];
    if (coverBegin_[object] == end)
        return true;  // the box, already tested, is the object's cover
    for (int k = coverBegin_[object]; k < end; ++k) {
        ++*tests;
        if (shaft.mayIntersect(covers_[k]))
            return true;
    }
    return false;
}

int ObjectBvh::build(std::vector<int>& order, int begin, int end, int depth) {
    depth_ = std::max(depth_, depth);
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Bounds3 bounds, centroids;
    int minObject = INT_MAX;
    for (int k = begin; k < end; ++k) {
        bounds.extend(bounds_[order[k]]);
        centroids.extend(centroid(bounds_[order[k]]));
        minObject = std::min(minObject, order[k]);
    }
    nodes_[index].bounds = bounds;
    nodes_[index].minObject = minObject;

    const int n = end - begin;
    auto makeLeaf = [&] {
        nodes_[index].offset = begin;
        nodes_[index].count = n;
        return index;
    };
    if (n == 1)
        return makeLeaf();

    const Vec3 extent = centroids.diagonal();
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    int mid = begin;
    if (extent[axis] > 0.0 && depth < kSahDepth) {
        // Binned SAH (pbrt-v4's BVHAggregate::buildRecursive, in double).
        auto binOf = [&](int object) {
            const double t = (centroid(bounds_[object])[axis] - centroids.lo[axis]) / extent[axis];
            return std::clamp(static_cast<int>(t * kBins), 0, kBins - 1);
        };
        std::array<int, kBins> counts{};
        std::array<Bounds3, kBins> binBounds;
        for (int k = begin; k < end; ++k) {
            const int b = binOf(order[k]);
            ++counts[b];
            binBounds[b].extend(bounds_[order[k]]);
        }
        // cost[s]: split after bin s.
        std::array<double, kBins - 1> cost{};
        Bounds3 below;
        int countBelow = 0;
        for (int s = 0; s < kBins - 1; ++s) {
            below.extend(binBounds[s]);
            countBelow += counts[s];
            cost[s] = countBelow * surfaceArea(below);
        }
        Bounds3 above;
        int countAbove = 0;
        for (int s = kBins - 1; s >= 1; --s) {
            above.extend(binBounds[s]);
            countAbove += counts[s];
            cost[s - 1] += countAbove * surfaceArea(above);
        }
        int best = 0;
        for (int s = 1; s < kBins - 1; ++s)
            if (cost[s] < cost[best])
                best = s;
        const double area = surfaceArea(bounds);
        // Relative to visiting a leaf of n objects (one node test, then n box tests).
        const double splitCost = 1.0 + (area > 0.0 ? cost[best] / area : n);
        if (n <= kMaxLeafSize && splitCost >= n)
            return makeLeaf();
        mid = static_cast<int>(std::partition(order.begin() + begin, order.begin() + end,
                                              [&](int object) { return binOf(object) <= best; }) -
                               order.begin());
    } else if (n <= kMaxLeafSize) {
        return makeLeaf();
    }
    if (mid == begin || mid == end) {
        // Coincident centroids or too deep: split at the median, ties broken by index.
        mid = begin + n / 2;
        std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                         [&](int p, int q) {
                             const double cp = centroid(bounds_[p])[axis];
                             const double cq = centroid(bounds_[q])[axis];
                             return cp < cq || (cp == cq && p < q);
                         });
    }
    build(order, begin, mid, depth + 1);
    nodes_[index].offset = build(order, mid, end, depth + 1);
    return index;
}

int ObjectBvh::firstBlocker(const Shaft& shaft, std::span<const int> excluded,
                            std::uint64_t* boxTests) const {
    if (nodes_.empty())
        return -1;
    auto isExcluded = [&](int object) {
        return std::find(excluded.begin(), excluded.end(), object) != excluded.end();
    };
    std::uint64_t tests = 0;
    int best = INT_MAX;
    int stack[kStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const int index = stack[--top];
        const Node& node = nodes_[index];
        if (node.minObject >= best)
            continue;  // nothing lower below
        ++tests;
        if (!shaft.mayIntersect(node.bounds))
            continue;
        if (node.count == 0) {
            // Visit the child holding the lower indices first: it pushes best down sooner.
            const int first = index + 1, second = node.offset;
            if (nodes_[first].minObject < nodes_[second].minObject) {
                stack[top++] = second;
                stack[top++] = first;
            } else {
                stack[top++] = first;
                stack[top++] = second;
            }
            continue;
        }
        for (int k = node.offset; k < node.offset + node.count; ++k) {
            const int object = order_[k];
            if (object < best && !isExcluded(object) &&
                leafObjectMayMeet(shaft, node, object, &tests))
                best = object;
        }
    }
    if (boxTests)
        *boxTests += tests;
    return best == INT_MAX ? -1 : best;
}

}  // namespace irt
