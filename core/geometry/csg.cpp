// SPDX-License-Identifier: MIT
//
// CSG union and intersection (geometry/shape.h) by interval lists along the ray, as in
// Roth's ray casting of solids: each leaf contributes the span of the whole line inside it
// (one interval, the leaves being convex), a union merges its children's lists and an
// intersection intersects them; the boundaries of the root's list are the surface.
// Both operations are regularised: touching intervals merge in a union and zero-length
// overlaps vanish in an intersection, so faces shared by two children leave no seam.
//
// Lists live on a stack of spans with room for a few dozen inline, so a ray through a
// small tree allocates nothing.
#include <algorithm>

#include "geometry/shape.h"
#include "util/error.h"

namespace irt {

/// A stack of spans, inline up to kInline and on the heap beyond. Indices stay valid when
/// it moves to the heap; pointers and references do not.
class CsgTree::SpanStack {
public:
    static constexpr size_t kInline = 32;

    size_t size() const { return size_; }
    SolidSpan& operator[](size_t i) { return data_[i]; }
    void resize(size_t n) { size_ = n; }  ///< only to shrink
    void push(const SolidSpan& s) {
        if (size_ == capacity_)
            grow();
        data_[size_++] = s;
    }
    /// Sorts spans [begin, end) by entry and merges the ones that overlap or touch; returns
    /// the new end.
    size_t mergeUnion(size_t begin, size_t end);

private:
    void grow() {
        std::vector<SolidSpan> bigger(2 * capacity_);
        std::copy(data_, data_ + size_, bigger.begin());
        heap_.swap(bigger);
        data_ = heap_.data();
        capacity_ = heap_.size();
    }

    SolidSpan inline_[kInline];
    std::vector<SolidSpan> heap_;
    SolidSpan* data_ = inline_;
    size_t size_ = 0;
    size_t capacity_ = kInline;
};

CsgTree CsgTree::make(const ObjectDesc& csg, const Transform& objectToWorld) {
    if (!csg.isCsg())
        throw Error("CsgTree::make needs a union or intersection object");
    CsgTree tree;
    tree.bounds_ = tree.addNode(csg, objectToWorld, std::string());
    tree.findConvexParts(0);
    return tree;
}

Bounds3 CsgTree::addNode(const ObjectDesc& obj, const Transform& toWorld,
                         const std::string& inherited) {
    const std::string& material = obj.material.empty() ? inherited : obj.material;
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    if (obj.isPrimitive()) {
        Shape shape = Shape::make(obj.shape, toWorld);
        if (!shape.isSolid())
            throw Error("CSG children must be solids, not disks or polygons ('" + obj.name + "')");
        nodes_[index].leaf = leafCount();
        leaves_.push_back(std::move(shape));
        faceOffset_.push_back(faceCount_);
        faceCount_ += leaves_.back().faceCount();
        leafMaterial_.push_back(material);
        return leaves_.back().worldBounds();
    }
    if (!obj.isCsg())
        throw Error("CSG children must be primitives or CSG nodes, not groups ('" + obj.name +
                    "')");
    if (obj.children.empty())
        throw Error("CSG node '" + obj.name + "' has no children");
    const CsgOp op = std::get<CsgDesc>(obj.shape).op;
    nodes_[index].op = op;
    Bounds3 bounds;
    for (size_t i = 0; i < obj.children.size(); ++i) {
        const ObjectDesc& child = obj.children[i];
        const Transform childToWorld =
            child.transform ? toWorld * Transform::fromDesc(*child.transform) : toWorld;
        nodes_[index].children.push_back(static_cast<int>(nodes_.size()));
        const Bounds3 b = addNode(child, childToWorld, material);
        if (i == 0 || op == CsgOp::Union) {
            bounds.extend(b);
        } else {
            bounds.lo = glm::max(bounds.lo, b.lo);
            bounds.hi = glm::min(bounds.hi, b.hi);
        }
    }
    return bounds;
}

bool CsgTree::isConvex(int index) const {
    const Node& node = nodes_[index];
    if (node.leaf >= 0)
        return true;  // every primitive is convex
    if (node.op != CsgOp::Intersection)
        return false;
    return std::all_of(node.children.begin(), node.children.end(),
                       [&](int child) { return isConvex(child); });
}

void CsgTree::findConvexParts(int index) {
    if (isConvex(index)) {
        convexParts_.push_back(index);
        return;
    }
    if (nodes_[index].op == CsgOp::Union)
        for (const int child : nodes_[index].children) findConvexParts(child);
}

double CsgTree::partChord(int part, const Ray& worldRay, double tmin, double tmax) const {
    SpanStack s;
    evaluate(part, worldRay, s);
    double longest = 0.0;
    for (size_t i = 0; i < s.size(); ++i)
        longest = std::max(longest, std::min(s[i].t1, tmax) - std::max(s[i].t0, tmin));
    return longest;
}

std::vector<Bounds3> CsgTree::coverBoxes() const {
    Bounds3 bounds;
    std::vector<Bounds3> boxes = cover(0, &bounds);
    if (boxes.empty())  // an intersection whose children's bounds do not overlap
        boxes.push_back(bounds_);
    return boxes;
}

std::vector<Bounds3> CsgTree::cover(int index, Bounds3* bounds) const {
    const Node& node = nodes_[index];
    if (node.leaf >= 0) {
        *bounds = leaves_[node.leaf].worldBounds();
        return {*bounds};
    }
    std::vector<std::vector<Bounds3>> covers;
    std::vector<Bounds3> childBounds;
    for (const int child : node.children) {
        childBounds.emplace_back();
        covers.push_back(cover(child, &childBounds.back()));
    }
    std::vector<Bounds3> boxes;
    Bounds3& b = *bounds;
    b = childBounds[0];
    switch (node.op) {
        case CsgOp::Union:
            for (size_t i = 0; i < covers.size(); ++i) {
                b.extend(childBounds[i]);
                boxes.insert(boxes.end(), covers[i].begin(), covers[i].end());
            }
            return boxes;
        case CsgOp::Intersection: {
            // A point of an intersection is in every child: in one box of the smallest
            // child's cover and in every other child's bounds.
            size_t fewest = 0;
            for (size_t i = 0; i < covers.size(); ++i) {
                b.lo = glm::max(b.lo, childBounds[i].lo);
                b.hi = glm::min(b.hi, childBounds[i].hi);
                if (covers[i].size() < covers[fewest].size())
                    fewest = i;
            }
            for (Bounds3 box : covers[fewest]) {
                box.lo = glm::max(box.lo, b.lo);
                box.hi = glm::min(box.hi, b.hi);
                if (!box.isEmpty())
                    boxes.push_back(box);
            }
            return boxes;
        }
    }
    // A new operation (a difference) needs its own rule: the smallest child's boxes would
    // not hold it.
    throw Error("CsgTree::coverBoxes: an operation it does not know");
}

size_t CsgTree::SpanStack::mergeUnion(size_t begin, size_t end) {
    SpanStack& s = *this;
    for (size_t i = begin + 1; i < end; ++i) {  // insertion sort: lists are short
        const SolidSpan x = s[i];
        size_t j = i;
        for (; j > begin && s[j - 1].t0 > x.t0; --j) s[j] = s[j - 1];
        s[j] = x;
    }
    size_t w = begin;
    for (size_t i = begin; i < end; ++i) {
        if (w > begin && s[i].t0 <= s[w - 1].t1) {
            if (s[i].t1 > s[w - 1].t1) {
                s[w - 1].t1 = s[i].t1;
                s[w - 1].face1 = s[i].face1;
                s[w - 1].leaf1 = s[i].leaf1;
            }
        } else {
            s[w++] = s[i];
        }
    }
    return w;
}

void CsgTree::evaluate(int node, const Ray& ray, SpanStack& s) const {
    const Node& n = nodes_[node];
    if (n.leaf >= 0) {
        SolidSpan span;
        if (leaves_[n.leaf].span(ray, &span)) {
            span.face0 += faceOffset_[n.leaf];
            span.face1 += faceOffset_[n.leaf];
            span.leaf0 = span.leaf1 = n.leaf;
            s.push(span);
        }
        return;
    }
    const size_t begin = s.size();
    if (n.op == CsgOp::Union) {
        for (int child : n.children) evaluate(child, ray, s);
        s.resize(s.mergeUnion(begin, s.size()));
        return;
    }
    // Intersection: fold the children's sorted, disjoint lists into [begin, aEnd).
    evaluate(n.children[0], ray, s);
    for (size_t c = 1; c < n.children.size() && s.size() > begin; ++c) {
        const size_t aEnd = s.size();
        evaluate(n.children[c], ray, s);
        const size_t bEnd = s.size();
        size_t i = begin, j = aEnd;
        while (i < aEnd && j < bEnd) {
            const SolidSpan a = s[i], b = s[j];
            SolidSpan r = a;
            if (b.t0 > a.t0) {
                r.t0 = b.t0;
                r.face0 = b.face0;
                r.leaf0 = b.leaf0;
            }
            if (b.t1 < a.t1) {
                r.t1 = b.t1;
                r.face1 = b.face1;
                r.leaf1 = b.leaf1;
            }
            if (r.t0 < r.t1)
                s.push(r);
            if (a.t1 < b.t1)
                ++i;
            else
                ++j;
        }
        const size_t count = s.size() - bEnd;
        for (size_t k = 0; k < count; ++k) s[begin + k] = s[bEnd + k];
        s.resize(begin + count);
    }
}

bool CsgTree::intersect(const Ray& worldRay, double tmin, double tmax, SurfaceHit* hit) const {
    SpanStack s;
    evaluate(0, worldRay, s);
    for (size_t i = 0; i < s.size(); ++i) {
        const SolidSpan& span = s[i];
        if (span.t0 >= tmax)
            break;
        if (span.t0 > tmin) {
            hit->t = span.t0;
            hit->face = span.face0;
            hit->leaf = span.leaf0;
            return true;
        }
        if (span.t1 > tmin && span.t1 < tmax) {
            hit->t = span.t1;
            hit->face = span.face1;
            hit->leaf = span.leaf1;
            return true;
        }
    }
    return false;
}

bool CsgTree::occluded(const Ray& worldRay, double tmin, double tmax) const {
    SurfaceHit hit;
    return intersect(worldRay, tmin, tmax, &hit);
}

void CsgTree::finishHit(const Ray& worldRay, SurfaceHit* hit) const {
    SurfaceHit local = *hit;
    local.face -= faceOffset_[hit->leaf];
    leaves_[hit->leaf].finishHit(worldRay, &local);
    hit->p = local.p;
    hit->n = local.n;
    hit->uv = local.uv;
}

}  // namespace irt
