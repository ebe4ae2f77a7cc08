// SPDX-License-Identifier: MIT
#include "interp/segment_tree.h"

#include <algorithm>

#include "interp/shaft.h"

namespace irt {
namespace {

constexpr std::uint32_t kLeafItems = 4;

}  // namespace

Bounds3 RaySegment::bounds() const {
    if (kind != Kind::Sweep) {
        Bounds3 b = from;
        b.extend(to);
        return b;
    }
    Bounds3 b = from;
    for (int k = 0; k < 3; ++k) {
        if (to.lo[k] < 0.0)
            b.lo[k] = -kInfinity;
        if (to.hi[k] > 0.0)
            b.hi[k] = kInfinity;
    }
    return b;
}

bool RaySegment::mayIntersect(const Bounds3& box) const {
    if (box.isEmpty())
        return false;
    switch (kind) {
        case Kind::Between:
            return Shaft::between(from, to).mayIntersect(box);
        case Kind::ToPoint:
            return Shaft::towardsPoint(from, to.lo).mayIntersect(box);
        case Kind::Sweep: {
            // A ray p + t·d (unit d) farther than `reach` from its origin is farther than
            // the whole of `from` ∪ box is wide from every point of box; so only t ≤ reach
            // matters, and those points lie in the hull of `from` and from + reach·dirs (a
            // Minkowski sum of boxes is a box).
            Bounds3 both = from;
            both.extend(box);
            const double reach = 2.0 * glm::length(both.diagonal()) + 1.0;
            const Vec3 pad(reach * 1e-9);
            const Bounds3 far(from.lo + reach * to.lo - pad, from.hi + reach * to.hi + pad);
            return Shaft::between(from, far).mayIntersect(box);
        }
    }
    return true;
}

SegmentTree::Batch SegmentTree::build(std::vector<Item> items) {
    Batch b;
    b.items = std::move(items);
    if (b.items.empty())
        return b;
    b.nodes.reserve(2 * (b.items.size() / kLeafItems + 1));
    struct Range {
        std::uint32_t node, first, count;
    };
    b.nodes.push_back({});
    std::vector<Range> stack{{0, 0, std::uint32_t(b.items.size())}};
    while (!stack.empty()) {
        const Range r = stack.back();
        stack.pop_back();
        Bounds3 box, centres;
        for (std::uint32_t i = r.first; i < r.first + r.count; ++i) {
            box.extend(b.items[i].box);
            centres.extend(b.items[i].centre);
        }
        b.nodes[r.node].box = box;
        if (r.count <= kLeafItems) {
            b.nodes[r.node].first = r.first;
            b.nodes[r.node].count = r.count;
            continue;
        }
        const Vec3 ext = centres.diagonal();
        const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
        const std::uint32_t half = r.count / 2;
        auto first = b.items.begin() + r.first;
        std::nth_element(
            first, first + half, first + r.count,
            [axis](const Item& p, const Item& q) { return p.centre[axis] < q.centre[axis]; });
        const auto left = std::uint32_t(b.nodes.size());
        b.nodes.push_back({});
        b.nodes.push_back({});
        b.nodes[r.node].first = left;
        b.nodes[r.node].count = 0;
        stack.push_back({left, r.first, half});
        stack.push_back({left + 1, r.first + half, r.count - half});
    }
    return b;
}

void SegmentTree::add(std::vector<Item> items) {
    if (items.empty())
        return;
    // The binary-counter merge: absorb every batch at the end that is no larger.
    while (!batches_.empty() && batches_.back().items.size() <= items.size()) {
        auto& last = batches_.back().items;
        items.insert(items.end(), last.begin(), last.end());
        batches_.pop_back();
    }
    batches_.push_back(build(std::move(items)));
}

void SegmentTree::query(const Bounds3& box, const std::function<void(const Item&)>& f) const {
    std::vector<std::uint32_t> stack;
    for (const Batch& b : batches_) {
        if (b.nodes.empty())
            continue;
        stack.assign(1, 0);
        while (!stack.empty()) {
            const Node& n = b.nodes[stack.back()];
            stack.pop_back();
            if (!n.box.overlaps(box))
                continue;
            if (n.count == 0) {
                stack.push_back(n.first);
                stack.push_back(n.first + 1);
                continue;
            }
            for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
                if (b.items[i].box.overlaps(box))
                    f(b.items[i]);
        }
    }
}

void SegmentTree::compact(const std::function<bool(const Item&)>& keep) {
    std::vector<Item> live;
    for (const Batch& b : batches_)
        for (const Item& it : b.items)
            if (keep(it))
                live.push_back(it);
    batches_.clear();
    if (!live.empty())
        batches_.push_back(build(std::move(live)));
}

std::size_t SegmentTree::size() const {
    std::size_t n = 0;
    for (const Batch& b : batches_) n += b.items.size();
    return n;
}

std::size_t SegmentTree::bytes() const {
    std::size_t n = sizeof(*this);
    for (const Batch& b : batches_)
        n += b.items.capacity() * sizeof(Item) + b.nodes.capacity() * sizeof(Node);
    return n;
}

}  // namespace irt
