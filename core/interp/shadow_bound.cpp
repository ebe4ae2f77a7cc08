// SPDX-License-Identifier: MIT
//
// The half of the tree bound (interp/tree_bound.h) that proves each light's status over a
// node's hits: a lit light's shadow shaft clear of other objects, a blocked one inside some
// occluder's umbra (the samples' own occluders first, halving the hit box where no one
// occluder holds it), a light seen from inside a convex solid blocked by its own boundary,
// and a light facing away facing away everywhere.
#include <algorithm>
#include <cmath>

#include "interp/shaft.h"
#include "interp/tree_bound_context.h"
#include "render/whitted.h"

namespace irt {
namespace {

using namespace bound_detail;
using namespace lia;

/// The shaft of the shadow rays from the points of box to light.
Shaft shadowShaft(const Bounds3& box, const Light& light, const Scene& scene) {
    return light.type == LightDesc::Type::Point
               ? Shaft::towardsPoint(box, light.position)
               : Shaft::alongDirection(box, light.toLight, scene.bounds());
}

/// How many times a blocked light's hit box may be halved to prove it shadowed, each part
/// by its own occluder (TreeBounder::Context::umbraCovers): at most 2^5 parts. On the
/// museum walk, 3 halvings left 3.3% of the pixels "umbra unproven", 5 left 2.6%, with no
/// more build time; a cell really half lit fails sooner, its samples disagreeing.
constexpr int kUmbraSplits = 5;

}  // namespace

bool TreeBounder::Context::lightsHold(const RayTree& t, int object, const FaceGeometry& face,
                                      bool root, bool fromInside, bool planarRoot,
                                      const SurfacePoint<A>& hit, const Bounds3& hitBox,
                                      std::vector<const Light*>* lit) {
    const Scene& scene = self.scene_;
    // A shadow ray leaving a convex object from outside, with N·L > 0 (the shading proves
    // it for every lit light), cannot meet the object again; from inside it can.
    const int own[] = {object};
    const std::span<const int> excluded =
        fromInside ? std::span<const int>() : std::span<const int>(own);
    for (size_t l = 0; l < scene.lights().size(); ++l) {
        const Light& light = scene.lights()[l];
        const bool point = light.type == LightDesc::Type::Point;
        const LightStatus st = t.lights[l];
        // A lit light's shaft must stay clear and a blocked one's occluder stay put: an
        // edit that moves an object into or out of the region invalidates the cell.
        auto recordShadow = [&] {
            record(point ? RaySegment::toPoint(hitBox, light.position)
                         : RaySegment::sweep(hitBox, Bounds3(light.toLight, light.toLight)));
        };
        switch (st.kind()) {
            case LightStatus::Kind::Lit: {
                const Shaft shaft = shadowShaft(hitBox, light, scene);
                if (self.bvh_.firstBlocker(shaft, excluded) >= 0)
                    return fail(SlowReason::Shadow, "occluder in a shadow shaft");
                // A CSG object may shadow itself: the shadow ray leaves the (convex) leaf it
                // starts on for good, so only the other leaves could block it.
                if (root && rootCsg)
                    for (int j = 0; j < rootCsg->leafCount(); ++j)
                        if (j != rootLeaf &&
                            shaft.mayIntersect(paddedForRounding(rootCsg->leaf(j).worldBounds())))
                            return fail(SlowReason::Shadow, "CSG shadows itself");
                lit->push_back(&light);
                recordShadow();
                break;
            }
            case LightStatus::Kind::FacingAway: {
                // On a planar root face the sign of N·(Lp − p) is affine in p and p lies in
                // the hull of the 16 corner hits, where it is ≤ 0. Elsewhere: prove N·L < 0.
                if (planarRoot)
                    break;
                const T nl = point ? dot(hit.n, sub(constantVec(ar, light.position), hit.p))
                                   : dot(hit.n, constantVec(ar, light.toLight));
                if (!A::isBounded(nl) || !A::range(nl).isBelow(0.0))
                    return fail(SlowReason::Shadow, "terminator");
                break;
            }
            case LightStatus::Kind::Blocked: {
                // At the root, the samples' own occluders are tried first, each once.
                std::array<int, 16> sampled;
                size_t n = 0;
                for (int k = 0; k < 16 && root; ++k) {
                    const std::vector<int>& occ = *samples.occluders[k];
                    const int c = l < occ.size() ? occ[l] : -1;
                    if (c >= 0 &&
                        std::find(sampled.begin(), sampled.begin() + n, c) == sampled.begin() + n)
                        sampled[n++] = c;
                }
                const bool umbra =
                    fromInside ? selfShadowed(object, face, hit, hitBox, light)
                               : umbraCovers(hitBox, l, object, {sampled.data(), n}, kUmbraSplits);
                if (!umbra)
                    return fail(SlowReason::Shadow, "umbra unproven");
                recordShadow();
                break;
            }
        }
    }
    return true;
}

bool TreeBounder::Context::umbraCovers(const Bounds3& box, size_t l, int object,
                                       std::span<const int> sampled, int splits) const {
    if (oneUmbraHolds(box, l, object, sampled))
        return true;
    const Vec3 d = box.diagonal();
    const int axis = d.x >= d.y && d.x >= d.z ? 0 : d.y >= d.z ? 1 : 2;
    if (splits == 0 || !(d[axis] > 0.0))
        return false;
    // The halves share the plane at mid, so together they hold every point of box.
    const double mid = 0.5 * (box.lo[axis] + box.hi[axis]);
    Bounds3 lower = box, upper = box;
    lower.hi[axis] = mid;
    upper.lo[axis] = mid;
    return umbraCovers(lower, l, object, sampled, splits - 1) &&
           umbraCovers(upper, l, object, sampled, splits - 1);
}

bool TreeBounder::Context::oneUmbraHolds(const Bounds3& box, size_t l, int object,
                                         std::span<const int> sampled) const {
    const Light& light = self.scene_.lights()[l];
    for (const int c : sampled)
        if (self.umbraHolds(box, light, c))
            return true;
    bool umbra = false;
    int tries = 0;
    self.bvh_.forEachCandidate(shadowShaft(box, light, self.scene_), [&](int c) {
        umbra = c != object && self.umbraHolds(box, light, c);
        return !umbra && ++tries < 8;
    });
    return umbra;
}

bool TreeBounder::Context::selfShadowed(int object, const FaceGeometry& face,
                                        const SurfacePoint<A>& hit, const Bounds3& hitBox,
                                        const Light& light) const {
    // A shadow ray from a point of the solid's boundary heading inwards (N·L > 0, N the
    // inward normal here) must leave the solid again before it reaches a light outside it:
    // the base tracer then finds the solid itself as the occluder, provided the way out is
    // longer than its offset (and so is the rest of the way to the light).
    const bool point = light.type == LightDesc::Type::Point;
    const double eps =
        10.0 * std::max(WhittedTracer::rayEpsilon(hitBox.lo), WhittedTracer::rayEpsilon(hitBox.hi));
    const T nl = point ? dot(hit.n, normalized<A>(sub(constantVec(ar, light.position), hit.p)))
                       : dot(hit.n, constantVec(ar, light.toLight));
    if (!A::isBounded(nl))
        return false;
    if (face.kind == FaceGeometry::Kind::Sphere) {
        // The way out is the chord 2r·N·L.
        const bool outside = !point || glm::length(light.position - face.center) >
                                           face.radius + eps + 1e-9 * glm::length(light.position);
        return outside && A::range(nl).isAbove(eps / face.radius);
    }
    // A convex polyhedron (a box): the way out to the plane of face g, along a unit L, is at
    // least the distance of the point from that plane; so it is at least the smallest
    // distance of the hit box's corners from the planes of the other faces. The light is
    // outside when it lies beyond one of the planes.
    if (!A::range(nl).isAbove(0.0))
        return false;
    const Shape& shape = std::get<Shape>(self.scene_.objects()[object].geometry);
    bool lightOutside = !point;
    for (int g = 0; g < shape.faceCount(); ++g) {
        const auto other = shape.faceGeometry(g);
        if (!other || other->kind != FaceGeometry::Kind::ConvexPolygon || !other->solidFace)
            return false;  // not a polyhedron
        const double h = glm::dot(other->normal, other->vertices[0]);
        if (point && glm::dot(other->normal, light.position) - h > eps)
            lightOutside = true;
        if (glm::dot(other->normal, face.normal) > 1.0 - 1e-12)
            continue;  // the face the hits lie on
        for (int k = 0; k < 8; ++k)
            if (!(h - glm::dot(other->normal, hitBox.corner(k)) > eps))
                return false;
    }
    return lightOutside;
}

bool TreeBounder::umbraHolds(const Bounds3& hits, const Light& light, int occluder) const {
    // The points p whose segment to a point light meets a convex occluder C form a convex
    // set ({Lp + λ(c − Lp) : c ∈ C, λ ≥ 1}); for a directional light, C swept along −L. So
    // if the 8 corners of the box holding every hit point are in it, every hit point is.
    // The box must keep a gap from C, so the base tracer's shadow ray (which starts a tiny
    // offset from p) still meets C; and a point light must lie outside C.
    if (occluder < 0 || occluder >= int(scene_.objects().size()))
        return false;
    const SceneObject& c = scene_.objects()[occluder];
    const Bounds3 cb = c.bounds();
    const double gap =
        1e3 * WhittedTracer::rayEpsilon(hits.hi) + 1e3 * WhittedTracer::rayEpsilon(hits.lo);
    auto apart = [&](const Bounds3& a, const Bounds3& b) {
        for (int i = 0; i < 3; ++i)
            if (a.hi[i] + gap < b.lo[i] || b.hi[i] + gap < a.lo[i])
                return true;
        return false;
    };
    if (!apart(hits, cb))
        return false;
    const bool point = light.type == LightDesc::Type::Point;
    if (point && !apart(Bounds3(light.position, light.position), cb))
        return false;
    auto shadowRay = [&](int k) {
        const Vec3 q = hits.corner(k);
        return point ? Ray{q, light.position - q} : Ray{q, light.toLight};
    };
    const double tmax = point ? 1.0 : kInfinity;
    if (!c.isCsg()) {
        const Shape& shape = std::get<Shape>(c.geometry);
        for (int k = 0; k < 8; ++k) {
            SurfaceHit h;
            if (!shape.intersect(shadowRay(k), 0.0, tmax, &h))
                return false;
        }
        return true;
    }
    // A CSG solid is not convex, but a convex part of it that lies in it whole (a leaf or
    // an intersection under unions) is. The corners' segments must cross the part's inside
    // (a chord, not a graze): then every hit's segment does, enters the solid and, both its
    // ends lying outside the solid's box, crosses its boundary where the base tracer finds it.
    const CsgTree& csg = std::get<CsgTree>(c.geometry);
    const double minChord = 1e-6 * (point ? 1.0 : glm::length(cb.diagonal()));
    for (const int part : csg.convexParts()) {
        int k = 0;
        while (k < 8 && csg.partChord(part, shadowRay(k), 0.0, tmax) > minChord) ++k;
        if (k == 8)
            return true;
    }
    return false;
}

}  // namespace irt
