// SPDX-License-Identifier: MIT
//
// The interpolant renderer's builds (SPEC 3, 4): the memoized extremal-ray samples of a
// cell's corners, their ray trees compared, the tree bound, and the installed interpolant.
// The per-pixel paths that ask for them are in interp_renderer.cpp.
#include "interp/interp_renderer.h"

#include <algorithm>
#include <memory>
#include <new>

#include "interp/coverage.h"
#include "interp/error_metric.h"
#include "render/whitted.h"

namespace irt {
namespace {

/// The interned ray tree of a record. A blocked light is recorded as blocked, not by what:
/// when several objects share a shadow (a ceiling of beams) the 16 samples name different
/// occluders, and the umbra proof needs only one that covers the whole cell. Each Sample
/// keeps its own occluders for that proof.
const RayTree* internRecord(const ShadeRecord& r, RayTreeTable& table) {
    if (r.object < 0)
        return table.background();
    RayTreeBuilder b(r.object, r.face, static_cast<int>(r.lights.size()));
    for (size_t l = 0; l < r.lights.size(); ++l) {
        switch (r.lights[l].status) {
            case ShadeRecord::LightStatus::Lit:
                b.setLight(int(l), LightStatus::lit());
                break;
            case ShadeRecord::LightStatus::Blocked:
                b.setLight(int(l), LightStatus::blocked());
                break;
            case ShadeRecord::LightStatus::FacingAway:
                b.setLight(int(l), LightStatus::facingAway());
                break;
        }
    }
    b.setTir(r.tir);
    if (r.reflected)
        b.setReflected(internRecord(*r.reflected, table));
    if (r.refracted)
        b.setRefracted(internRecord(*r.refracted, table));
    return b.intern(table);
}

/// Why two interned ray trees differ, as a slow-path reason.
SlowReason difference(const RayTree& a, const RayTree& b) {
    if (a.object != b.object || a.face != b.face)
        return SlowReason::Silhouette;
    if (a.tir != b.tir)
        return SlowReason::Tir;
    if (a.lights.size() != b.lights.size())
        return SlowReason::Shadow;
    for (size_t l = 0; l < a.lights.size(); ++l)
        if (!(a.lights[l] == b.lights[l]))
            return SlowReason::Shadow;
    for (auto child : {&RayTree::reflected, &RayTree::refracted}) {
        if ((a.*child == nullptr) != (b.*child == nullptr))
            return SlowReason::Tir;
        if (a.*child && a.*child != b.*child) {
            const SlowReason r = difference(*(a.*child), *(b.*child));
            return r == SlowReason::Silhouette ? SlowReason::Shadow : r;  // a bundle's occluder
        }
    }
    return SlowReason::Shadow;
}

}  // namespace

const Sample& InterpRenderer::sample(int object, ObjectTrees& trees, int fp, const LatticeKey& key,
                                     RayCounts& counts) {
    if (const Sample* known = trees.samples[fp]->find(key, frame_))
        return *known;
    return trees.samples[fp]->getOrCompute(
        key,
        [&] {
            // The cache's first sample since it was last emptied lists it for the sweep.
            std::atomic<bool>& listed = trees.listed[size_t(fp)];
            if (!listed.load(std::memory_order_relaxed) &&
                !listed.exchange(true, std::memory_order_relaxed)) {
                try {
                    listedSamples_.push_back({&trees, fp});
                } catch (...) {
                    listed.store(false, std::memory_order_relaxed);  // the next miss lists it
                    throw;
                }
            }
            traced_.fetch_add(1, std::memory_order_relaxed);
            ++counts.secondary;  // counted with the child rays: an extremal ray is not an eye ray
            const Tree& tree = *trees.trees[fp];
            const Ray line = fromCoords(tree.facePair(), tree.toWorld(key));
            const SceneObject& o = scene_->objects()[object];
            Sample s;
            Hit hit;
            hit.object = object;
            // The object lies between the face pair's planes, t ∈ [0, 1] along the line; the
            // margins only absorb rounding.
            const bool found = std::visit(
                [&](const auto& g) {
                    if (!g.intersect(line, -0.5, 1.5, &hit.surface))
                        return false;
                    g.finishHit(line, &hit.surface);
                    return true;
                },
                o.geometry);
            if (!found) {
                s.tree = rayTrees_->background();
                return s;
            }
            hit.face = hit.surface.face;
            hit.material = o.materials[o.isCsg() ? hit.surface.leaf : 0];
            ShadeRecord record;
            int nodesLeft = kMaxRecordedNodes;
            record.nodesLeft = &nodesLeft;
            s.radiance = tracer_->shade(line, hit, 0, counts, &record);
            if (nodesLeft < 0) {  // not all of it recorded: no tree to compare (build())
                s.tree = nullptr;
                return s;
            }
            s.tree = internRecord(record, *rayTrees_);
            for (size_t l = 0; l < record.lights.size(); ++l) {
                if (record.lights[l].status != ShadeRecord::LightStatus::Blocked)
                    continue;
                s.occluders.resize(record.lights.size(), -1);
                s.occluders[l] = record.lights[l].occluder;
            }
            s.p = hit.surface.p;
            s.uv = hit.surface.uv;
            s.weight = record.diffuseWeight;
            if (options_.reweightLights) {
                const std::vector<Color> unit = unitRadianceByLight(record, *scene_);
                s.unitByLight.resize(unit.size());
                for (size_t l = 0; l < unit.size(); ++l)
                    s.unitByLight[l] = {unit[l],
                                        l < record.lights.size() ? record.lights[l].diffuse : 0.0};
            }
            occluderBytes_.fetch_add(s.heapBytes(), std::memory_order_relaxed);
            return s;
        },
        frame_);
}

InterpRenderer::Tree::PayloadPtr InterpRenderer::build(int object, ObjectTrees& trees, int fp,
                                                       const Cell& cell, RayCounts& counts,
                                                       int* asked, Dependency* dep) {
    // SPEC 4.1 first: the 16 ray trees must agree and every sample must hit o. Samples are
    // traced corner by corner and the first disagreement ends the build, so an invalid
    // cell does not pay for the rest of its corners (a child traces them if it needs them).
    Tree::PayloadPtr in(new (interpolantPool_.allocate()) Interpolant(), InterpolantDelete{this});
    in->revision = revisions_.fetch_add(1, std::memory_order_relaxed) + 1;
    std::array<const Sample*, 16> s;
    for (int k = 0; k < 16; ++k) {
        s[k] = &sample(object, trees, fp, cell.latticeCorner(k), counts);
        *asked = k + 1;
        in->radiance[k] = s[k]->radiance;
        if (!s[k]->tree) {
            in->reason = SlowReason::Unbounded;
            in->detail = "ray tree too large to record";
            return in;
        }
        in->reason = SlowReason::Silhouette;
        if (s[k]->tree->isMiss()) {
            in->detail = "sample misses the object";
            return in;
        }
        if (s[k]->tree != s[0]->tree) {
            in->reason = difference(*s[0]->tree, *s[k]->tree);
            in->detail = "ray trees differ";
            return in;
        }
    }
    in->reason = SlowReason::None;
    validate(object, fp, cell, s, *in, dep);
    if (in->textured)
        texturedBytes_.fetch_add(sizeof(TexturedSamples), std::memory_order_relaxed);
    if (in->lightSplit)
        texturedBytes_.fetch_add(in->lightSplit->bytes(), std::memory_order_relaxed);
    if (in->valid) {
        // The objects and lights of the (shared) ray tree, for editing (SPEC 8).
        int rootObjectHits = 0;
        auto walk = [&](auto& self, const RayTree* t) -> void {
            if (!t)
                return;
            if (t->isMiss()) {
                dep->seesBackground = true;
                return;
            }
            dep->objects.push_back(t->object);
            rootObjectHits += t->object == object ? 1 : 0;
            for (size_t l = 0; l < t->lights.size(); ++l)
                if (t->lights[l].kind() == LightStatus::Kind::Lit)
                    dep->lights.push_back(int(l));
            self(self, t->reflected);
            self(self, t->refracted);
        };
        walk(walk, s[0]->tree);
        dep->rootObjectOnce = rootObjectHits == 1;
        for (std::vector<int>* v : {&dep->objects, &dep->lights}) {
            std::sort(v->begin(), v->end());
            v->erase(std::unique(v->begin(), v->end()), v->end());
        }
    }
    return in;
}

const Interpolant& InterpRenderer::interpolant(int object, ObjectTrees& trees, int fp, Cell& cell,
                                               RayCounts& counts) {
    if (const Interpolant* known = cell.payload())
        return *known;
    int asked = 0;
    Dependency dep;
    Tree::PayloadPtr mine = build(object, trees, fp, cell, counts, &asked, &dep);
    if (mine->valid) {
        // Registered before the install: a loser's deleter releases its entry again.
        dep.cell = &cell;
        dep.object = object;
        dep.fp = fp;
        mine->dependency = registerDependency(std::move(dep));
    }
    const Interpolant* ours = mine.get();
    const Interpolant* winner = cell.offerPayload(std::move(mine));
    // Two threads may build the same cell at once; only the installed one counts.
    if (winner == ours) {
        built_.fetch_add(1, std::memory_order_relaxed);
        lookups_.fetch_add(std::uint64_t(asked), std::memory_order_relaxed);
        if (winner->valid)
            valid_.fetch_add(1, std::memory_order_relaxed);
    }
    return *winner;
}

void InterpRenderer::validate(int object, int fp, const Cell& cell,
                              const std::array<const Sample*, 16>& s, Interpolant& out,
                              Dependency* dep) const {
    const CellRays rays{trees_[object]->trees[fp]->facePair(), cell.centre(), cell.halfWidths()};
    CellSamples cs;
    for (int k = 0; k < 16; ++k) {
        cs.uv[k] = s[k]->uv;
        cs.occluders[k] = &s[k]->occluders;
    }
    const TreeBound b =
        bounder_->bound(rays, object, *s[0]->tree, cs, boundEpsilon(options_.epsilon),
                        options_.unsafeSkipNonlinearity, &dep->segments, options_.reweightLights);
    out.bound = b.error;
    out.axisError = b.axisError;
    out.valid = b.valid;
    if (b.valid && !b.rootHits.isEmpty()) {
        // The far side of the hits along the pair's direction.
        const FacePair& pair = rays.fp;
        out.hitPlane = pair.sign > 0 ? b.rootHits.hi[pair.axis] : b.rootHits.lo[pair.axis];
    }
    out.reason = b.reason;
    out.detail = b.detail;
    if (b.valid && b.lightSplit) {
        // Every sample has the same tree, so the same lit lights; their unit parts become
        // the split's samples (a sample without them leaves the interpolant unsplit). A
        // textured root's part is T(uv)·ρ_d·W_l + U_l, kept as W_l and U_l.
        auto split = std::make_unique<LightSplit>(*b.lightSplit);
        // The samples are the tracer's, a rounding away from what the parts bound (S, of a
        // textured root, is its radiance less T·ρ_d·W: rounding of the radiance's size).
        split->debt = tracedError([&](int k) { return s[k]->radiance; });
        if (split->weight)
            split->weight->debt = tracedError([&](int k) { return s[k]->weight; });
        bool complete = true;
        for (int l : split->lights) {
            std::array<Color, 16> unit{};
            std::array<double, 16> weight{};
            for (int k = 0; k < 16; ++k) {
                complete = complete && size_t(l) < s[k]->unitByLight.size();
                if (!complete)
                    break;
                const Sample::LightPart& part = s[k]->unitByLight[size_t(l)];
                unit[k] = part.radiance;
                if (b.texture) {
                    weight[k] = part.rootDiffuse;
                    unit[k] -= b.texture->lookup(s[k]->uv) * b.textureTint * part.rootDiffuse;
                }
            }
            split->unit.push_back(unit);
            if (split->weight)
                split->weight->unit.push_back(weight);
        }
        if (complete)
            out.lightSplit = std::move(split);
    }
    if (!b.valid || !b.texture)
        return;
    // The texture is looked up after interpolation: keep (u,v), W and the rest apart.
    auto t = std::make_unique<TexturedSamples>();
    t->texture = b.texture;
    t->tint = b.textureTint;
    t->material = b.textureMaterial;
    t->parts = b.textureParts;
    t->map = b.uvMap;
    for (int k = 0; k < 16; ++k) {
        t->uv[k] = s[k]->uv;
        t->weight[k] = s[k]->weight;
        t->rest[k] = s[k]->radiance - b.texture->lookup(s[k]->uv) * b.textureTint * s[k]->weight;
    }
    out.textured = std::move(t);
}

}  // namespace irt
