// SPDX-License-Identifier: MIT
//
// What an edit keeps of the pixel cache (InterpOptions::reusePixels; interp_pixels.cpp
// records it). After an edit (applyEdit), a pixel is still exact unless
//   - its object changed, or its object's shading did, or those of a hit of its tree;
//   - a changed region meets its eye segment (the eye to the hit; the eye ray itself for
//     the background), a segment between two hits of its tree, or the segment from a hit
//     to a lit or blocked light; a reflected or refracted ray that left the scene may meet
//     any region;
//   - its interpolant was dropped (then it is rendered again) or re-weighted (then it is
//     interpolated again at its own ray);
// and a light colour edit sums a traced pixel again with the new colours (exact: its
// radiance is linear in each light's colour; a pixel with a ray tree as rest + Σ colour ⊙
// unit). An edit of the diffuse reflectance ρ_d alone (a diffuse colour, a texture, a
// texture's content) moves a traced pixel without reflected or refracted rays to the new
// ρ_d at its hit, also exactly: its radiance is ambient·ρ_d + Σ colour ⊙ (ρ_d·diffuse_l +
// a specular part), and the record keeps
// ρ_d, the diffuse weights and the specular parts apart, so the radiance sums afresh from
// the new ρ_d (its hit's texture coordinates and material are kept for this; no term is
// found by difference, so no rounding of the old colours stays behind). A light moved (or
// turned) drops every interpolant, but a traced pixel without reflected or refracted rays
// is still exact in every other light's part: the next frame shades the moved light alone
// at its hit, kept exactly for this (relightPixel), with a shadow ray and no eye ray; a
// pixel with a ray tree is rendered again. A light added is shaded the same way; a light
// removed takes its part out of every traced pixel, ray trees included (linear in its
// colour, as above). A new ambient colour sums a traced pixel without reflected or
// refracted rays again with ambient·ρ_d at its hit, with no ray; one with a ray tree is
// rendered again. A new background colour reaches a pixel only along a ray that left the
// scene: the eye ray's (its radiance is the new colour) or one of its tree's (rendered
// again). A frame from the same camera takes such pixels
// as they are and renders only the others; a camera move starts afresh. The records keep
// hit points as floats, so the segment tests pad by float rounding.
#include <algorithm>
#include <array>
#include <vector>

#include <oneapi/tbb/parallel_for.h>

#include "interp/float_segments.h"
#include "interp/interp_renderer.h"
#include "util/parallel.h"

namespace irt {
namespace {

/// A changed region grown by 10^-6 of its own coordinates, a margin for the tests'
/// arithmetic near it. The rounding of the float points a test starts or ends at scales
/// with those points, not with the region: floatSlack adds it.
Bounds3 withMargin(const Bounds3& b) {
    return grown(b, 1e-6 * (glm::abs(b.lo) + glm::abs(b.hi) + Vec3(1.0)));
}

/// Whether `box` may meet a segment from a point of `from` to `to`: the segments lie in the
/// box of both.
bool segmentsMayMeet(const Bounds3& from, const Vec3& to, const Bounds3& box) {
    Bounds3 hull = from;
    hull.extend(to);
    return hull.overlaps(box);
}

/// Whether `box` may meet a ray from a point of `from` along `dir`: h + t·dir ∈ box for some
/// h ∈ from, t ≥ 0, that is the ray from the origin meets box − from (grown by its rounding).
bool raysMayMeet(const Bounds3& from, const Vec3& dir, const Bounds3& box) {
    Bounds3 diff{box.lo - from.hi, box.hi - from.lo};
    const Vec3 pad = 1e-9 * (glm::abs(diff.lo) + glm::abs(diff.hi) + Vec3(1.0));
    diff = {diff.lo - pad, diff.hi + pad};
    return segmentMayMeet(Vec3(0.0), dir, kInfinity, diff);
}

}  // namespace

std::uint64_t InterpRenderer::invalidatePixels(const SceneChange& change, const Scene& scene) {
    if (!pixels_.valid)
        return 0;
    // Light bits are 8 wide: more lights than that leave every traced pixel Traced.
    const int newLights = int(scene.lights().size());
    if ((change.resetsEverything() && !change.onlyLights) || pixels_.lights > kMaxPixelLights ||
        newLights > kMaxPixelLights || change.lightMap.size() != size_t(pixels_.lights)) {
        pixels_.valid = false;
        return 0;
    }
    const auto& oldLights = scene_->lights();
    std::uint8_t recolored = 0, moved = 0;
    for (size_t l = 0; l < change.lights.size(); ++l) {
        if (change.lights[l] == SceneChange::LightChange::Power)
            recolored |= std::uint8_t(1u << l);
        if (change.lights[l] == SceneChange::LightChange::Geometry)
            moved |= std::uint8_t(1u << l);
    }
    // A light added or removed (or the lights in a new order): the records' light bits and
    // parts move to the new indices after the tests below, which use the old ones.
    bool remap = newLights != pixels_.lights;
    for (size_t l = 0; l < change.lightMap.size(); ++l)
        remap = remap || change.lightMap[l] != int(l);
    const bool added = newLights > int(std::count_if(change.lightMap.begin(), change.lightMap.end(),
                                                     [](int to) { return to >= 0; }));
    std::vector<Bounds3> allRegions;
    for (const Bounds3& b : change.regions) allRegions.push_back(withMargin(b));
    const bool any = change.any();
    const int w = pixels_.width, h = pixels_.height, lights = pixels_.lights;
    const Vec3 eye = pixels_.eye;
    std::vector<std::uint64_t> keptRows(size_t(h), 0);
    // Whether a region may meet any segment of pixels [p0, p1): the eye segments and those
    // between a tree's hits lie in the box of the eye and the hits; a point light's, in the
    // box of the light and the hits; a directional light's rays leave the hits' box along
    // it. Runs that no region may meet skip the segment tests of their pixels.
    const std::vector<Bounds3> none;
    auto regionsNear = [&](size_t p0, size_t p1) -> const std::vector<Bounds3>& {
        if (allRegions.empty())
            return none;
        Bounds3 hits;
        unsigned bits = 0;
        for (size_t p = p0; p < p1; ++p) {
            const PixelRecord& r = pixels_.records[p];
            if (r.dirty || r.kind == PixelRecord::Traced)
                continue;  // redone anyway: regions make a change
            if (r.kind == PixelRecord::Background)
                return allRegions;
            hits.extend(toVec(r.p));
            if (r.kind == PixelRecord::Interpolated)
                continue;
            bits |= r.lit | r.blocked;
            if (r.kind != PixelRecord::Tree)
                continue;
            const PixelTree& t = pixels_.trees[r.tree - 1];
            for (int k = 0; k < t.count; ++k) {
                if (t.nodes[size_t(k)].object < 0)
                    return allRegions;
                hits.extend(toVec(t.nodes[size_t(k)].p));
                bits |= t.nodes[size_t(k)].lights;
            }
        }
        if (hits.isEmpty())
            return none;
        hits = grown(hits, glm::max(floatSlack(hits.lo), floatSlack(hits.hi)));
        for (const Bounds3& box : allRegions) {
            if (segmentsMayMeet(hits, eye, box))
                return allRegions;
            for (int l = 0; l < lights; ++l) {
                if (!(bits >> l & 1u))
                    continue;
                const Light& light = oldLights[size_t(l)];
                if (light.type == LightDesc::Type::Point
                        ? segmentsMayMeet(hits, light.position, box)
                        : raysMayMeet(hits, light.toLight, box))
                    return allRegions;
            }
        }
        return none;
    };
    constexpr int kRun = 32;
    parallelFor(0, h, [&](int j) {
        const std::vector<Bounds3>* near = &none;
        for (int i = 0; i < w; ++i) {
            const size_t p = size_t(j) * size_t(w) + size_t(i);
            if (i % kRun == 0)
                near = &regionsNear(p, p + size_t(std::min(kRun, w - i)));
            const std::vector<Bounds3>& regions = *near;
            PixelRecord& r = pixels_.records[p];
            if (r.dirty)
                continue;
            bool dirty = false;
            const Vec3 hit = toVec(r.p);
            if (r.kind == PixelRecord::Background) {
                const Vec3 d = pixels_.d00 + (i + 0.5) * pixels_.dx + (j + 0.5) * pixels_.dy;
                for (const Bounds3& b : regions)
                    dirty = dirty || segmentMayMeet(eye, d, kInfinity, b);
                // Its radiance is the background colour, whatever else changed.
                if (!dirty && change.backgroundChanged)
                    pixels_.image.at(i, j) = toPixel(scene.settings().background);
            } else {
                const int o = r.object;
                auto changed = [&](int object) {
                    return change.objectMap[size_t(object)] < 0 ||
                           change.shadingChanged[size_t(object)];
                };
                // Whether a region meets the segment a→b, or the segments from a to the
                // lights in `bits`. The points are floats: each box grows by their slack.
                auto meets = [&](const Vec3& a, const Vec3& b) {
                    const Vec3 slack = glm::max(floatSlack(a), floatSlack(b));
                    for (const Bounds3& box : regions)
                        if (segmentMayMeet(a, b - a, 1.0, grown(box, slack)))
                            return true;
                    return false;
                };
                auto meetsLights = [&](const Vec3& a, unsigned bits) {
                    const Vec3 slack = floatSlack(a);
                    for (int l = 0; l < lights; ++l) {
                        if (!(bits >> l & 1u))
                            continue;
                        const Light& light = oldLights[size_t(l)];
                        for (const Bounds3& box : regions)
                            if (light.type == LightDesc::Type::Point
                                    ? segmentMayMeet(a, light.position - a, 1.0, grown(box, slack))
                                    : segmentMayMeet(a, light.toLight, kInfinity,
                                                     grown(box, slack)))
                                return true;
                    }
                    return false;
                };
                const PixelTree* tree =
                    r.kind == PixelRecord::Tree ? &pixels_.trees[r.tree - 1] : nullptr;
                // A Local pixel of an object whose materials changed only in ρ_d is moved to
                // the new ρ_d at its hit (below), if nothing else reaches it.
                // (A Local record has its light parts whenever the scene has lights.)
                PixelLightPart* parts = lights > 0 && !pixels_.units.empty()
                                            ? &pixels_.units[p * size_t(lights)]
                                            : nullptr;
                const bool local = r.kind == PixelRecord::Local && (parts || lights == 0) &&
                                   change.objectMap[size_t(o)] >= 0 && r.material >= 0 &&
                                   change.materialMap[size_t(r.material)] >= 0;
                const bool retint = local && change.diffuseOnly[size_t(o)];
                // One whose materials changed in their specular colour or roughness too is
                // shaded again at its hit in the next frame (relightPixel), without a ray.
                const bool reshade = local && !retint && change.localOnly[size_t(o)];
                // An interpolated pixel of such an object keeps its interpolant if that was
                // retinted (its revision is new: interpolated again below).
                const bool mayBeRetinted = r.kind == PixelRecord::Interpolated &&
                                           change.objectMap[size_t(o)] >= 0 &&
                                           change.diffuseOnly[size_t(o)];
                dirty = (changed(o) && !retint && !reshade && !mayBeRetinted) ||
                        (r.kind == PixelRecord::Traced && any) || meets(eye, hit);
                if (!dirty && (r.kind == PixelRecord::Local || tree))
                    dirty = meetsLights(hit, r.lit | r.blocked);
                std::uint8_t lit = r.lit;
                for (int k = 0; tree && k < tree->count && !dirty; ++k) {
                    const PixelTree::Node& n = tree->nodes[size_t(k)];
                    const Vec3 from = n.parent < 0 ? hit : toVec(tree->nodes[size_t(n.parent)].p);
                    // A ray that left the scene may meet any region, and brings the
                    // background.
                    dirty = n.object < 0 ? !regions.empty() || change.backgroundChanged
                                         : changed(n.object) || meets(from, toVec(n.p)) ||
                                               meetsLights(toVec(n.p), n.lights);
                    lit |= n.lights;  // a superset of the lit ones: recolouring is exact anyway
                }
                // A moved or added light may now reach any hit, whatever its old segments
                // met: a Local pixel shades it afresh at its hit in the next frame
                // (relightPixel), keeping the other lights' parts; a pixel with a ray tree
                // is redone. (An added light's bit is set by remapPixelLights.)
                if (!dirty && (moved || added) && r.kind != PixelRecord::Interpolated) {
                    if (r.kind == PixelRecord::Local && (parts || lights == 0))
                        r.relight = std::uint8_t(r.relight | moved);
                    else
                        dirty = true;
                }
                if (!dirty && reshade)
                    r.reshade = true;
                // A new ρ_d at the hit: its radiance sums afresh from it (recordedRadiance).
                if (!dirty && retint) {
                    const Color rho = diffuseReflectance(
                        scene, change.materialMap[size_t(r.material)], pixels_.local[p].uv);
                    dirty = !keptAsFloats(rho);  // a float would make it 0 or inf
                    if (!dirty)
                        r.rho = toFloats(rho);
                }
                // A new ambient colour: a Local pixel sums again with it (its ambient part is
                // ambient·ρ_d at its hit); a pixel with a ray tree holds ambient parts through
                // its reflectances, and is redone. (An interpolated pixel is interpolated
                // again if its interpolant was re-weighted, or redone: below.)
                const bool reambient = !dirty && change.ambientChanged && local;
                if (!reambient && !dirty && change.ambientChanged &&
                    r.kind != PixelRecord::Interpolated)
                    dirty = true;
                if (!dirty && !remap && !r.relight && !r.reshade &&
                    ((lit & recolored) || retint || reambient) && (parts || lights == 0) &&
                    (r.kind == PixelRecord::Local || tree))
                    dirty = !resumPixel(scene, r, parts, lights, i, j);  // linear in colours
                if (!dirty && r.kind == PixelRecord::Interpolated) {
                    // Its interpolant: dropped (render it again) or re-weighted (interpolate
                    // it again); trees are still the old ones here.
                    const Interpolant* in = pixels_.cells[p]->payload();
                    if (!in || !in->valid || (mayBeRetinted && in->revision == r.revision))
                        dirty = true;
                    else if (in->revision != r.revision)
                        r.reinterpolate = true;
                }
                if (!dirty) {
                    r.object = change.objectMap[size_t(o)];
                    // Materials are indexed in name order: one added or removed shifts the
                    // others, whichever objects use them.
                    if (r.material >= 0) {
                        const int m = change.materialMap[size_t(r.material)];
                        r.material = m >= 0 && m <= INT16_MAX ? std::int16_t(m) : std::int16_t(-1);
                    }
                    if (tree)
                        for (int k = 0; k < tree->count; ++k) {
                            std::int32_t& object =
                                pixels_.trees[r.tree - 1].nodes[size_t(k)].object;
                            if (object >= 0)
                                object = change.objectMap[size_t(object)];
                        }
                }
            }
            r.dirty = dirty;
            keptRows[size_t(j)] += dirty ? 0 : 1;
        }
    });
    std::uint64_t kept = 0;
    if (remap) {
        remapPixelLights(change, scene);  // may redo a few more
        for (const PixelRecord& r : pixels_.records) kept += r.dirty ? 0 : 1;
        return kept;
    }
    for (std::uint64_t k : keptRows) kept += k;
    return kept;
}

void InterpRenderer::remapPixelLights(const SceneChange& change, const Scene& scene) {
    const int from = pixels_.lights, to = int(scene.lights().size());
    const std::vector<int>& map = change.lightMap;
    auto remapped = [&](std::uint8_t bits) {
        std::uint8_t out = 0;
        for (int l = 0; l < from; ++l)
            if ((bits >> l & 1u) && map[size_t(l)] >= 0)
                out = std::uint8_t(out | 1u << map[size_t(l)]);
        return out;
    };
    std::uint8_t added = std::uint8_t((1u << to) - 1u);
    for (int target : map)
        if (target >= 0)
            added = std::uint8_t(added & ~(1u << target));
    // The parts move within their array, one pixel's row at a time: a fresh array for the
    // new layout (69 MB at 1200x900 with four lights) took 120 ms to fault in, more than
    // the frame that follows. Fewer lights: rows move down, first to last; more: the array
    // grows and they move up, last to first. Either way a row is read whole before it is
    // written, and it lands only where rows already moved (or this one) were. Rows of
    // pixels not kept are left as they fall: recording a pixel writes its whole row.
    const size_t pixels = pixels_.records.size();
    auto moveRow = [&](size_t p) {
        const PixelRecord& r = pixels_.records[p];
        if (r.dirty || (r.kind != PixelRecord::Local && r.kind != PixelRecord::Tree))
            return;
        std::array<PixelLightPart, kMaxPixelLights> was;
        std::copy_n(pixels_.units.data() + p * size_t(from), from, was.begin());
        PixelLightPart* now = pixels_.units.data() + p * size_t(to);
        std::fill_n(now, to, PixelLightPart{});
        for (int l = 0; l < from; ++l)
            if (map[size_t(l)] >= 0)
                now[map[size_t(l)]] = was[size_t(l)];
    };
    if (to <= from) {
        for (size_t p = 0; p < pixels; ++p) moveRow(p);
        pixels_.units.resize(pixels * size_t(to));
    } else {
        pixels_.units.resize(pixels * size_t(to));
        for (size_t p = pixels; p-- > 0;) moveRow(p);
    }
    const int w = pixels_.width;
    parallelFor(0, pixels_.height, [&](int j) {
        for (int i = 0; i < w; ++i) {
            const size_t p = size_t(j) * size_t(w) + size_t(i);
            PixelRecord& r = pixels_.records[p];
            if (r.dirty || (r.kind != PixelRecord::Local && r.kind != PixelRecord::Tree))
                continue;
            const PixelLightPart* now = pixels_.units.data() + p * size_t(to);
            r.lit = remapped(r.lit);
            r.blocked = remapped(r.blocked);
            r.relight = remapped(r.relight);
            if (r.kind == PixelRecord::Tree) {
                // Kept only when no light was added (invalidatePixels): its hits' segments
                // to the removed lights go with them.
                PixelTree& t = pixels_.trees[r.tree - 1];
                for (int k = 0; k < t.count; ++k)
                    t.nodes[size_t(k)].lights = remapped(t.nodes[size_t(k)].lights);
            } else {
                r.relight = std::uint8_t(r.relight | added);
            }
            // A removed light's part goes (its radiance is linear in each light's colour);
            // the others are summed with their new colours, or in relightPixel.
            if (!r.relight && !r.reshade && !resumPixel(scene, r, now, to, i, j))
                r.dirty = true;
        }
    });
    pixels_.lights = to;
}

}  // namespace irt
