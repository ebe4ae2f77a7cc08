// SPDX-License-Identifier: MIT
//
// The half of the tree bound (interp/tree_bound.h) that walks the ray tree: each node's hit
// region and coverage, its local shading and its children as linear intervals over the
// cell, summed into the radiance and its error. The proofs that the lights' statuses hold
// at each node are in shadow_bound.cpp.
#include "interp/tree_bound.h"

#include <algorithm>
#include <cmath>

#include "interp/radiance_bound.h"
#include "interp/shaft.h"
#include "interp/texture_bound.h"
#include "interp/tree_bound_context.h"
#include "render/whitted.h"

namespace irt {
namespace {

using namespace bound_detail;
using namespace lia;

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

std::array<T, 3> constantRgb(const A& ar, const Color& c) {
    return {ar.constant(Interval(c.x)), ar.constant(Interval(c.y)), ar.constant(Interval(c.z))};
}

}  // namespace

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
        Radiance r{constantRgb(ar, bg), std::nullopt, {}, std::nullopt};
        if (split) {
            r.rest = r.total;
            r.unit.resize(scene.lights().size());
            r.ambient = constantRgb(ar, Color(0.0));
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
        // Each (u,v) padded as uvAlong pads a pixel's: a corner on a check's edge leaves
        // the hull's side on it, and a ray of the cell may round across.
        bool oneCheck = tex.isChecker();
        const auto check = oneCheck ? checkAround(tex, samples.uv[0]) : std::nullopt;
        oneCheck = oneCheck && check;
        for (int k = 1; k < 16 && oneCheck; ++k)
            oneCheck = checkAround(tex, samples.uv[k]) == check;
        if (oneCheck) {
            // Constant over the cell when all 16 (u,v), padded, fall in one check: (u,v) is
            // affine in the hit point and the hits lie in the hull of the 16 corner hits.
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

    Radiance out{{*local->specular[0], *local->specular[1], *local->specular[2]},
                 std::nullopt,
                 {},
                 std::nullopt};
    std::array<T, 3>& total = out.total;
    if (imageTexture)
        rootWeight = std::array<T, 3>{*local->weight[0], *local->weight[1], *local->weight[2]};
    else
        for (int ch = 0; ch < 3; ++ch)
            total[ch] = total[ch] + *local->weight[ch] * Interval(lm.diffuse[ch]);
    if (split) {
        // A texture looked up after interpolation keeps W apart: its parts by light go to
        // rootWeightByLight (and its ambient part is W's constant), and out's parts are of
        // the rest S only. The local ambient term is ambient·ρ_d: its part is ρ_d.
        std::array<T, 3> ambient = constantRgb(ar, Color(0.0));
        if (!imageTexture)
            for (int ch = 0; ch < 3; ++ch) ambient[ch] = ar.constant(Interval(lm.diffuse[ch]));
        out.rest = constantRgb(ar, Color(0.0));
        out.ambient = ambient;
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
        add(*out.ambient, *c.ambient);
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
        TextureBoundParts& parts = out.textureParts;
        auto padded = [](const Interval& r) {
            return r + Interval::symmetric(kUvRoundingPad * (r.magnitude() + 1.0));
        };
        const Interval ur = padded(u.range()), vr = padded(v.range());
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
        ls.ambient = part(*total->ambient);
        // A sum of constants: its range holds the exact part, the same at every ray of the
        // cell. Its midpoint moves the samples, and the slack covers the midpoint's error.
        for (int ch = 0; ch < 3; ++ch) {
            const Interval r = (*total->ambient)[ch].range();
            const Interval mid = (Interval(r.lower()) + Interval(r.upper())) * Interval(0.5);
            ls.ambientUnit[ch] = mid.lower();
            ls.ambientSlack[ch] = std::max((Interval(r.upper()) - Interval(mid.lower())).upper(),
                                           (Interval(mid.lower()) - Interval(r.lower())).upper());
        }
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
