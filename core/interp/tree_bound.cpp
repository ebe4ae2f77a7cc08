// SPDX-License-Identifier: MIT
#include "interp/tree_bound.h"

#include <algorithm>
#include <cmath>

#include "interp/lia_geometry.h"
#include "interp/radiance_bound.h"
#include "interp/shaft.h"
#include "interp/texture_bound.h"
#include "render/whitted.h"

namespace irt {
namespace {

using namespace lia;
using A = LinearArith;
using T = LinearInterval;
using Rgb = std::array<std::optional<T>, 3>;

bool isBlack(const Color& c) {
    return c.x <= 0.0 && c.y <= 0.0 && c.z <= 0.0;
}

Bounds3 intersectBoxes(const Bounds3& a, const Bounds3& b) {
    Bounds3 r;
    for (int k = 0; k < 3; ++k) {
        r.lo[k] = std::max(a.lo[k], b.lo[k]);
        r.hi[k] = std::min(a.hi[k], b.hi[k]);
    }
    return r.isEmpty() ? a : r;  // both hold every hit; only rounding could empty it
}

struct Failure {
    SlowReason reason = SlowReason::None;
    const char* detail = nullptr;
};

/// A bundle's radiance, and with the light split (SPEC 8) its light-independent part R and
/// each light's part U_l for a unit colour: total = R + Σ colour_l ⊙ U_l.
struct Radiance {
    std::array<T, 3> total;
    std::optional<std::array<T, 3>> rest;
    std::vector<std::optional<std::array<T, 3>>> unit;  ///< per scene light; nullopt: none
};

/// The shaft of the shadow rays from the points of box to light.
Shaft shadowShaft(const Bounds3& box, const Light& light, const Scene& scene) {
    return light.type == LightDesc::Type::Point
               ? Shaft::towardsPoint(box, light.position)
               : Shaft::alongDirection(box, light.toLight, scene.bounds());
}

std::array<T, 3> constantRgb(const A& ar, const Color& c) {
    return {ar.constant(Interval(c.x)), ar.constant(Interval(c.y)), ar.constant(Interval(c.z))};
}

}  // namespace

/// How many times a blocked light's hit box may be halved to prove it shadowed, each part
/// by its own occluder (TreeBounder::Context::umbraCovers): at most 2^5 parts. On the
/// museum walk, 3 halvings left 3.3% of the pixels "umbra unproven", 5 left 2.6%, with no
/// more build time; a cell really half lit fails sooner, its samples disagreeing.
constexpr int kUmbraSplits = 5;

struct TreeBounder::Context {
    Context(const TreeBounder& bounder, const CellRays& rays, const CellSamples& s,
            std::vector<RaySegment>* segs)
        : self(bounder), cell(rays), samples(s), segments(segs), ar{LinearDomain(rays.delta)} {}

    const TreeBounder& self;
    const CellRays& cell;
    const CellSamples& samples;
    /// Where the shafts proven clear (or blocked) go, for the dependencies (SPEC 8); or null.
    std::vector<RaySegment>* segments;
    /// Whether to split the radiance by light (TreeBounder::bound's lightSplit).
    bool split = false;
    A ar;
    Failure failure;
    /// The root's image texture: its diffuse weight W, kept apart from the rest.
    const Texture* texture = nullptr;
    Color tint{0.0};
    int material = -1;  ///< with `texture`: the root's material
    std::optional<std::array<T, 3>> rootWeight;
    /// With the split and `texture`: per scene light, its part of W for a unit colour
    /// (nullopt: the light does not reach the root).
    std::vector<std::optional<T>> rootWeightByLight;
    std::optional<SurfacePoint<A>> rootHit;
    Bounds3 rootHitBox;  ///< the root hits' box (the shadow shafts' start)
    std::optional<UvMap> uvMap;
    /// The root's CSG object and the leaf its face belongs to (null for a primitive).
    const CsgTree* rootCsg = nullptr;
    int rootLeaf = -1;

    void record(const RaySegment& s) {
        if (segments)
            segments->push_back(s);
    }
    bool fail(SlowReason r, const char* detail) {
        if (failure.reason == SlowReason::None)
            failure = {r, detail};
        return false;
    }

    /// The radiance of the bundle b along ray tree t, or nullopt (failure set).
    /// parent: the object the bundle leaves (−1 at the root); insideOf: the solid its
    /// origin is inside (−1: in the open); originBox: where its origins lie.
    std::optional<Radiance> node(const Bundle<A>& b, const RayTree& t, int parent, int insideOf,
                                 const Bounds3& originBox);
    /// Whether every point of box lies in the umbra of some convex occluder of light l (not
    /// `object`): of one for the whole box, or else of one for each half of it, halving
    /// the longer sides up to `splits` times. A ceiling of panels shades a floor cell so:
    /// no one panel holds the cell's whole shadow shaft, but each holds a part's.
    bool umbraCovers(const Bounds3& box, size_t l, int object, std::span<const int> sampled,
                     int splits) const;
    /// Whether one occluder's umbra holds all of box: one of `sampled` (the samples' own
    /// occluders, at the root), or else one of the first objects its shaft may meet.
    bool oneUmbraHolds(const Bounds3& box, size_t l, int object,
                       std::span<const int> sampled) const;
    /// Inside a convex solid: whether its own boundary blocks `light` at every hit.
    bool selfShadowed(int object, const FaceGeometry& face, const SurfacePoint<A>& hit,
                      const Bounds3& hitBox, const Light& light) const;
    /// Whether every light's status in t holds for every hit of the node.
    bool lightsHold(const RayTree& t, int object, const FaceGeometry& face, bool root,
                    bool fromInside, bool planarRoot, const SurfacePoint<A>& hit,
                    const Bounds3& hitBox, std::vector<const Light*>* lit);
};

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

std::optional<Radiance> TreeBounder::Context::node(const Bundle<A>& b, const RayTree& t, int parent,
                                                   int insideOf, const Bounds3& originBox) {
    const Scene& scene = self.scene_;
    const bool root = parent < 0;
    if (t.isMiss()) {
        // Every ray of the bundle leaves the scene: nothing in the region it sweeps, which
        // lies in the hull of the origins and the origins moved past the scene's bounds.
        if (root)
            return fail(SlowReason::Silhouette, "sample misses the object"), std::nullopt;
        if (insideOf >= 0)  // a bundle inside a solid must meet its boundary
            return fail(SlowReason::Silhouette, "bundle inside a solid misses it"), std::nullopt;
        const Bounds3 dirs = rangeBox<A>(b.dir);
        const double reach =
            2.0 * glm::length(scene.bounds().diagonal()) + glm::length(originBox.diagonal()) + 1.0;
        Bounds3 far;
        far.extend(originBox.lo + reach * dirs.lo);
        far.extend(originBox.lo + reach * dirs.hi);
        far.extend(originBox.hi + reach * dirs.lo);
        far.extend(originBox.hi + reach * dirs.hi);
        // Each far point p + reach·d lies in originBox + reach·dirs, the box spanned by the
        // four extreme combinations above (a Minkowski sum of boxes is a box); reach takes
        // it past the scene's bounds for every unit d.
        const Bounds3 farBox = {far.lo - Vec3(reach * 1e-9), far.hi + Vec3(reach * 1e-9)};
        const int own[] = {parent};
        if (!isBounded<A>(b.dir) ||
            self.bvh_.firstBlocker(Shaft::between(originBox, farBox), own) >= 0)
            return fail(SlowReason::Shadow, "object in a reflected or refracted bundle"),
                   std::nullopt;
        record(RaySegment::sweep(originBox, dirs));
        const Color bg = scene.settings().background;
        Radiance r{constantRgb(ar, bg), std::nullopt, {}};
        if (split) {
            r.rest = r.total;
            r.unit.resize(scene.lights().size());
        }
        return r;
    }

    const int object = t.object;
    const SceneObject& obj = scene.objects()[object];
    // A CSG object's face is a face of one of its leaves (convex primitives).
    const CsgTree* csg = obj.isCsg() ? &std::get<CsgTree>(obj.geometry) : nullptr;
    int leaf = 0, leafFace = t.face;
    if (csg) {
        if (!root)
            return fail(SlowReason::Unbounded, "CSG face seen in a reflection or refraction"),
                   std::nullopt;
        leaf = -1;
        for (int i = 0; i < csg->leafCount() && leaf < 0; ++i)
            if (t.face >= csg->leafFaceOffset(i) &&
                t.face < csg->leafFaceOffset(i) + csg->leaf(i).faceCount())
                leaf = i;
        if (leaf < 0)
            return fail(SlowReason::Unbounded, "CSG face"), std::nullopt;
        leafFace = t.face - csg->leafFaceOffset(leaf);
    }
    const Shape& shape = csg ? csg->leaf(leaf) : std::get<Shape>(obj.geometry);
    const auto face = shape.faceGeometry(leafFace);
    if (!face)
        return fail(SlowReason::Unbounded, "curved side or non-round face"), std::nullopt;
    const bool planar = face->isPlanar();
    const bool solid = shape.isSolid();
    if (!root) {
        if (insideOf >= 0 && insideOf != object)
            return fail(SlowReason::Unbounded, "object inside a refracting solid"), std::nullopt;
        if (insideOf < 0 && object == parent)
            return fail(SlowReason::Silhouette, "bundle meets its own object"), std::nullopt;
    }
    const bool inside = insideOf == object;

    const char* why = nullptr;
    const auto hit = intersectFace(ar, b, *face, inside, &why);
    if (!hit)
        return fail(root ? SlowReason::Nonlinearity : SlowReason::Silhouette, why), std::nullopt;
    Bounds3 hitBox;
    if (root) {
        if (csg) {
            Bounds3 box;
            if (!proveCsgCoverage(cell, *csg, leaf, leafFace, &box))
                return fail(SlowReason::Silhouette, "CSG face coverage unproven"), std::nullopt;
            hitBox = intersectBoxes(paddedForRounding(box), paddedForRounding(rangeBox<A>(hit->p)));
            rootCsg = csg;
            rootLeaf = leaf;
        } else {
            if (!proveCoverage(cell, *face))
                return fail(SlowReason::Silhouette, "face coverage unproven"), std::nullopt;
            hitBox = intersectBoxes(planar ? planarCornerHitBox(cell, *face) : faceHitBox(*face),
                                    paddedForRounding(rangeBox<A>(hit->p)));
        }
    } else {
        // The bundle's first hit: on the face, on the side it comes from (a convex solid is
        // entered through a face whose normal opposes the rays and left through one along
        // them; a line meets it in one interval, so that point is the first), beyond the
        // base tracer's self-intersection offset, and nothing else in between.
        if (!provePointOnFace(ar, hit->p, *face))
            return fail(SlowReason::Silhouette, "bundle leaves the face"), std::nullopt;
        if (planar && (solid ? hit->frontSide == inside : inside))
            return fail(SlowReason::Silhouette, "bundle meets the face from behind"), std::nullopt;
        const double offset = 4.0 * std::max(WhittedTracer::rayEpsilon(originBox.lo),
                                             WhittedTracer::rayEpsilon(originBox.hi));
        if (!A::isBounded(hit->t) || !A::range(hit->t).isAbove(offset))
            return fail(SlowReason::Silhouette, "bundle hit too close"), std::nullopt;
        hitBox = intersectBoxes(faceHitBox(*face), paddedForRounding(rangeBox<A>(hit->p)));
        const int ends[] = {parent, object};
        if (self.bvh_.firstBlocker(Shaft::between(originBox, hitBox), ends) >= 0)
            return fail(SlowReason::Shadow, "object in a reflected or refracted bundle"),
                   std::nullopt;
        record(RaySegment::between(originBox, hitBox));
    }

    const Material& m = scene.materials()[obj.materials[csg ? leaf : 0]];
    if (csg && (t.reflected || t.refracted || t.tir))
        return fail(SlowReason::Unbounded, "reflection or refraction off a CSG face"), std::nullopt;
    LocalMaterial lm{m.diffuse, m.specular, m.roughness, scene.settings().ambient};
    bool imageTexture = false;
    if (m.texture >= 0) {
        const Texture& tex = scene.textures()[m.texture];
        if (!root)
            return fail(SlowReason::Unbounded, "texture seen in a reflection or refraction"),
                   std::nullopt;
        if (!planar)
            return fail(SlowReason::Unbounded, "texture on a curved face"), std::nullopt;
        bool oneCheck = tex.isChecker();
        for (int k = 1; k < 16 && oneCheck; ++k)
            oneCheck = tex.checkIndex(samples.uv[k]) == tex.checkIndex(samples.uv[0]);
        if (oneCheck) {
            // Constant over the cell when all 16 (u,v) fall in one check: (u,v) is affine in
            // the hit point and the hits lie in the hull of the 16 corner hits.
            lm.diffuse *= tex.lookup(samples.uv[0]);
        } else {
            // Looked up after interpolation, at the pixel's own (u,v) (Interpolant::at): for
            // a checker, either colour may be looked up.
            uvMap = planarUvMap(shape, t.face, *face);
            if (!uvMap)
                return fail(SlowReason::Unbounded, "texture mapping"), std::nullopt;
            imageTexture = true;
            texture = &tex;
            tint = m.diffuse;
            material = obj.materials[csg ? leaf : 0];
        }
    }

    std::vector<const Light*> lit;
    if (!lightsHold(t, object, *face, root, inside, root && planar, *hit, hitBox, &lit))
        return std::nullopt;
    const V3<T> I = root ? normalized<A>(b.dir) : b.dir;
    std::vector<LitTerms<A>> byLit;
    const auto local = localShading(ar, hit->p, hit->n, I, lm, lit, &why, split ? &byLit : nullptr);
    if (!local)
        return fail(SlowReason::Nonlinearity, why), std::nullopt;

    Radiance out{{*local->specular[0], *local->specular[1], *local->specular[2]}, std::nullopt, {}};
    std::array<T, 3>& total = out.total;
    if (imageTexture)
        rootWeight = std::array<T, 3>{*local->weight[0], *local->weight[1], *local->weight[2]};
    else
        for (int ch = 0; ch < 3; ++ch)
            total[ch] = total[ch] + *local->weight[ch] * Interval(lm.diffuse[ch]);
    if (split) {
        // A texture looked up after interpolation keeps W apart: its parts by light go to
        // rootWeightByLight, and out's parts are of the rest S only.
        std::array<T, 3> rest = constantRgb(ar, Color(0.0));
        if (!imageTexture)
            for (int ch = 0; ch < 3; ++ch)
                rest[ch] = ar.constant(Interval(lm.ambient[ch]) * Interval(lm.diffuse[ch]));
        out.rest = rest;
        out.unit.resize(scene.lights().size());
        if (imageTexture)
            rootWeightByLight.assign(scene.lights().size(), std::nullopt);
        for (size_t i = 0; i < lit.size(); ++i) {
            const size_t l = size_t(lit[i] - scene.lights().data());
            std::array<T, 3> unit = byLit[i].specular;
            if (imageTexture)
                rootWeightByLight[l] = byLit[i].diffuse;
            else
                for (int ch = 0; ch < 3; ++ch)
                    unit[ch] = byLit[i].diffuse * Interval(lm.diffuse[ch]) + unit[ch];
            out.unit[l] = unit;
        }
    }

    Color kr = m.reflect;
    const Color kt = m.transmit;
    auto addChild = [&](const Color& k, const Radiance& c) {
        auto add = [&](std::array<T, 3>& to, const std::array<T, 3>& from) {
            for (int ch = 0; ch < 3; ++ch) to[ch] = to[ch] + from[ch] * Interval(k[ch]);
        };
        add(total, c.total);
        if (!split || !out.rest || !c.rest)
            return;
        add(*out.rest, *c.rest);
        for (size_t l = 0; l < out.unit.size(); ++l) {
            if (!c.unit[l])
                continue;
            if (!out.unit[l])
                out.unit[l] = constantRgb(ar, Color(0.0));
            add(*out.unit[l], *c.unit[l]);
        }
    };
    if (!isBlack(kt) && (t.tir || t.refracted)) {
        const double eta = !solid ? 1.0 : (inside ? m.ior : 1.0 / m.ior);
        Interval kRange;
        std::optional<V3<T>> dir;
        if (eta == 1.0) {
            dir = I;  // refractDir with η = 1 returns I itself
            kRange = Interval(1.0);
        } else {
            dir = refracted(ar, I, hit->n, eta, &kRange);
        }
        if (t.tir) {
            // Total internal reflection at every ray: k < 0 over the cell.
            if (!kRange.isBelow(0.0))
                return fail(SlowReason::Tir, "critical angle inside the cell"), std::nullopt;
            kr += kt;
        } else {
            if (!dir)
                return fail(SlowReason::Tir, "critical angle inside the cell"), std::nullopt;
            const int childInside = solid ? (inside ? -1 : object) : -1;
            const auto child = node({hit->p, *dir}, *t.refracted, object, childInside, hitBox);
            if (!child)
                return std::nullopt;
            addChild(kt, *child);
        }
    }
    if (!isBlack(kr) && t.reflected) {
        const auto child = node({hit->p, reflected<A>(I, hit->n)}, *t.reflected, object,
                                inside ? object : -1, hitBox);
        if (!child)
            return std::nullopt;
        addChild(kr, *child);
    }
    if (root) {
        rootHit = hit;
        rootHitBox = hitBox;
    }
    for (int ch = 0; ch < 3; ++ch)
        if (!A::isBounded(total[ch]))
            return fail(SlowReason::Nonlinearity, "overflow"), std::nullopt;
    return out;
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

TreeBound TreeBounder::bound(const CellRays& cell, int object, const RayTree& tree,
                             const CellSamples& samples, double epsilon, bool skipNonlinearity,
                             std::vector<RaySegment>* segments, bool splitLights) const {
    TreeBound out;
    if (!isValidCell(cell)) {
        out.reason = SlowReason::Unbounded;
        out.detail = "invalid cell";
        return out;
    }
    Context ctx(*this, cell, samples, segments);
    ctx.split = splitLights;
    const Bundle<A> lines = cellLines(ctx.ar, cell.fp, cell.centre);
    Bounds3 front;
    front.extend(fromCoords(cell.fp, cellCorner(cell, 0)).origin);
    front.extend(fromCoords(cell.fp, cellCorner(cell, 15)).origin);
    if (tree.object != object) {
        out.reason = SlowReason::Silhouette;
        out.detail = "ray tree of another object";
        return out;
    }
    const auto total = ctx.node(lines, tree, -1, -1, paddedForRounding(front));
    if (!total) {
        out.reason = ctx.failure.reason;
        out.detail = ctx.failure.detail;
        return out;
    }

    // Per channel: the error bound e and the lower end of the exact radiance's range.
    std::array<double, 3> error{}, lower{};
    out.axisError.fill(0.0);
    if (!ctx.texture) {
        for (int ch = 0; ch < 3; ++ch) {
            error[ch] = total->total[ch].errorBound();
            lower[ch] = total->total[ch].range().lower();
            for (int i = 0; i < 4; ++i)
                out.axisError[i] = std::max(out.axisError[i], total->total[ch].axisError(i));
        }
    } else {
        // L = T(uv)·ρ_d·W + S, interpolated as T(uv)·ρ_d·W̃ + S̃ (tree_bound.h).
        const UvMap& m = *ctx.uvMap;
        const V3<T> rel = sub(ctx.rootHit->p, constantVec(ctx.ar, m.c));
        const T u = dot(constantVec(ctx.ar, m.gu), rel) + m.uv0.x;
        const T v = dot(constantVec(ctx.ar, m.gv), rel) + m.uv0.y;
        // The fitted map differs from the shape's own (u,v) by rounding only.
        constexpr double kUvPad = 1e-9;
        TextureBoundParts& parts = out.textureParts;
        const Interval ur = u.range() + Interval::symmetric(kUvPad),
                       vr = v.range() + Interval::symmetric(kUvPad);
        parts.u = {ur.lower(), ur.upper()};
        parts.v = {vr.lower(), vr.upper()};
        for (int ch = 0; ch < 3; ++ch) {
            const LinearInterval& w = (*ctx.rootWeight)[ch];
            const LinearInterval& s = total->total[ch];
            const Interval wr = w.range(), sr = s.range();
            parts.wError[ch] = w.errorBound();
            parts.wLower[ch] = wr.lower();
            parts.wUpper[ch] = wr.upper();
            parts.sError[ch] = s.errorBound();
            parts.sLower[ch] = sr.lower();
            for (int i = 0; i < 4; ++i) {
                parts.wAxis[ch][i] = w.axisError(i);
                parts.sAxis[ch][i] = s.axisError(i);
            }
        }
        const TextureBound tb = boundTexture(parts, *ctx.texture, ctx.tint);
        if (!tb.ok) {
            out.reason = tb.reason;
            out.detail = tb.detail;
            return out;
        }
        error = tb.error;
        lower = tb.lower;
        out.axisError = tb.axisError;
        out.uvMap = *ctx.uvMap;
        out.textureMaterial = ctx.material;
        out.texture = ctx.texture;
        out.textureTint = ctx.tint;
    }
    out.error = std::max({error[0], error[1], error[2]});
    if (ctx.split && total->rest) {
        auto part = [](const std::array<T, 3>& f) {
            LightSplit::Part p;
            for (int ch = 0; ch < 3; ++ch) {
                p.error[ch] = f[ch].errorBound();
                p.lower[ch] = f[ch].range().lower();
                for (int i = 0; i < 4; ++i) p.axis[ch][i] = f[ch].axisError(i);
            }
            return p;
        };
        LightSplit ls;
        ls.rest = part(*total->rest);
        for (size_t l = 0; l < total->unit.size(); ++l) {
            if (!total->unit[l])
                continue;
            ls.lights.push_back(int(l));
            ls.parts.push_back(part(*total->unit[l]));
        }
        if (ctx.texture) {
            LightSplit::Weight& w = ls.weight.emplace();
            w.ambient = scene_.settings().ambient;
            for (int l : ls.lights) {
                LightSplit::WeightPart p;  // zero where the light reaches deeper nodes only
                if (const std::optional<T>& f = ctx.rootWeightByLight[size_t(l)]) {
                    const Interval r = f->range();
                    p = {f->errorBound(), r.lower(), r.upper(), {}};
                    for (int i = 0; i < 4; ++i) p.axis[i] = f->axisError(i);
                }
                w.parts.push_back(p);
            }
        }
        out.lightSplit = std::move(ls);
    }
    if (!skipNonlinearity)
        for (int ch = 0; ch < 3; ++ch) {
            // Every base radiance of the cell is ≥ lower.
            if (!channelWithinTolerance(error[ch], lower[ch], epsilon)) {
                out.reason = SlowReason::Nonlinearity;
                out.detail = "bound exceeds epsilon";
                return out;
            }
        }
    out.valid = true;
    out.rootHits = ctx.rootHitBox;
    return out;
}

}  // namespace irt
