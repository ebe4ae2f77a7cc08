// SPDX-License-Identifier: MIT
//
// Editing (SPEC 8): the interpolant renderer's dependency entries, the segment tree over
// them, light re-weighting, and applyEdit, which moves the renderer onto the edited scene
// keeping every interpolant the edit provably leaves alone (interp_renderer.h).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <oneapi/tbb/parallel_for.h>

#include "interp/error_metric.h"
#include "interp/interp_renderer.h"
#include "interp/radiance_bound.h"
#include "interval/interval.h"
#include "util/parallel.h"

namespace irt {
namespace {

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

/// Calls f(j, c'_l − c_l) for each entry j of ls.lights (light l) whose colour differs
/// between the lights `before` and `after`.
template <typename Lights, typename F>
void forEachColourChange(const LightSplit& ls, const Lights& before, const Lights& after, F&& f) {
    for (size_t j = 0; j < ls.lights.size(); ++j) {
        const size_t l = size_t(ls.lights[j]);
        const Color delta = after[l].color - before[l].color;
        if (delta != Color(0.0))
            f(j, delta);
    }
}

/// Moves the samples s by Δ ⊙ U_k, U_k = unit(k), and adds to `debt` what that may cost
/// beyond the parts' bounds (LightSplit::debt): |Δ|·unitError, for how far each U_k may lie
/// from the exact part, and the rounding of Δ, of the product and of the sum, at the sizes
/// they have (a unit roundoff each, doubled for the rounding of this sum itself).
template <typename Unit>
void moveSamples(std::array<Color, 16>& s, const Color& delta, Unit&& unit, const Color& unitError,
                 Color& debt) {
    std::array<double, 3> worst{};
    for (int k = 0; k < 16; ++k) {
        const Color term = delta * unit(k);
        for (int ch = 0; ch < 3; ++ch)
            worst[ch] = std::max(worst[ch], std::abs(s[k][ch]) + 2.0 * std::abs(term[ch]));
        s[k] += term;
    }
    for (int ch = 0; ch < 3; ++ch)
        debt[ch] += 2.0 * (std::abs(delta[ch]) * unitError[ch] + kUnitRoundoff * worst[ch]);
}

/// Channel ch of a split's sum R + a ⊙ A + Σ c_l ⊙ U_l for the scene `after` (its ambient
/// colour a and light colours c_l): the error bound, the range's lower end and the axis
/// errors, each a sum of the parts' in outward-rounded interval arithmetic; the error with
/// the split's debt too.
struct PartSum {
    Interval error, lower;
    std::array<Interval, 4> axis;
};
PartSum sumParts(const LightSplit& ls, const Scene& after, int ch) {
    PartSum sum{
        Interval(ls.rest.error[ch]) + Interval(ls.debt[ch]), Interval(ls.rest.lower[ch]), {}};
    for (int i = 0; i < 4; ++i) sum.axis[i] = Interval(ls.rest.axis[ch][i]);
    auto add = [&](const Interval& c, const LightSplit::Part& p) {
        sum.error = sum.error + c * Interval(p.error[ch]);
        sum.lower = sum.lower + c * Interval(p.lower[ch]);
        for (int i = 0; i < 4; ++i) sum.axis[i] = sum.axis[i] + c * Interval(p.axis[ch][i]);
    };
    add(Interval(after.settings().ambient[ch]), ls.ambient);
    for (size_t j = 0; j < ls.lights.size(); ++j)
        add(Interval(after.lights()[size_t(ls.lights[j])].color[ch]), ls.parts[j]);
    return sum;
}

}  // namespace

std::size_t InterpRenderer::Dependency::heapBytes() const {
    return objects.capacity() * sizeof(int) + lights.capacity() * sizeof(int) +
           segments.capacity() * sizeof(RaySegment);
}

std::uint32_t InterpRenderer::registerDependency(Dependency d) {
    d.alive = true;
    const std::size_t heap = d.heapBytes();
    std::lock_guard lock(depsMutex_);
    std::uint32_t index;
    if (!freeDeps_.empty()) {
        index = freeDeps_.back();
        freeDeps_.pop_back();
        d.generation = deps_[index].generation;
        deps_[index] = std::move(d);
    } else {
        index = std::uint32_t(deps_.size());
        deps_.push_back(std::move(d));
        dependencyBytes_.fetch_add(sizeof(Dependency), std::memory_order_relaxed);
    }
    dependencyBytes_.fetch_add(heap, std::memory_order_relaxed);
    unindexed_.push_back(index);
    ++liveDeps_;
    return index + 1;
}

void InterpRenderer::releaseDependency(std::uint32_t dependency) {
    std::lock_guard lock(depsMutex_);
    Dependency& d = deps_[dependency - 1];
    dependencyBytes_.fetch_sub(d.heapBytes(), std::memory_order_relaxed);
    const std::uint32_t generation = d.generation + 1;
    d = Dependency();
    d.generation = generation;
    freeDeps_.push_back(dependency - 1);
    --liveDeps_;
}

void InterpRenderer::indexDependencies() {
    // Between frames: no build registers or releases anything now.
    std::vector<SegmentTree::Item> items;
    for (std::uint32_t e : unindexed_) {
        const Dependency& d = deps_[e];
        if (!d.alive)
            continue;
        for (size_t k = 0; k < d.segments.size(); ++k) {
            const RaySegment& s = d.segments[k];
            items.push_back({s.bounds(), s.from.center(), e, std::uint32_t(k), d.generation});
        }
    }
    unindexed_.clear();
    segmentTree_.add(std::move(items));
    // Released entries leave their items behind; rebuild once they outnumber the live ones.
    std::size_t liveSegments = 0;
    for (const Dependency& d : deps_) liveSegments += d.alive ? d.segments.size() : 0;
    if (segmentTree_.size() > 2 * liveSegments + 4096)
        segmentTree_.compact([&](const SegmentTree::Item& it) {
            return deps_[it.entry].alive && deps_[it.entry].generation == it.generation;
        });
}

void InterpRenderer::evictSamples(LatticeCache<Sample>& cache) {
    std::size_t heap = 0;
    cache.evictAll([&](const Sample& s) { heap += s.heapBytes(); });
    occluderBytes_.fetch_sub(heap, std::memory_order_relaxed);
}

void InterpRenderer::dropStaleSamples() {
    // Cache by cache in parallel (no frame runs; the node arena is thread-safe).
    parallelFor(std::size_t(0), listedSamples_.size(),
                [&](std::size_t k) { evictSamples(listedSamples_[k].cache()); });
    unlistSamples();
    rayTrees_ = std::make_unique<RayTreeTable>();
    evictedSinceCompaction_ = 0;
    compactedTreeBytes_ = rayTrees_->bytes();
    samplesStale_ = false;
}

bool InterpRenderer::reweight(Interpolant& in, const Scene& scene) const {
    if (in.textured)
        return reweightTextured(in, scene);
    LightSplit& ls = *in.lightSplit;
    const auto& before = scene_->lights();
    const auto& after = scene.lights();
    // The samples: L' = L + (a' − a) ⊙ A + Σ (c'_l − c_l) ⊙ U_l.
    const Color ambient = scene.settings().ambient - scene_->settings().ambient;
    if (ambient != Color(0.0))
        moveSamples(
            in.radiance, ambient, [&](int) { return ls.ambientUnit; }, ls.ambientSlack, ls.debt);
    forEachColourChange(ls, before, after, [&](size_t j, const Color& delta) {
        auto unit = [&](int k) { return ls.unit[j][k]; };
        moveSamples(in.radiance, delta, unit, tracedError(unit), ls.debt);
    });
    // The bound, per channel, in outward-rounded interval arithmetic.
    const double epsilon = boundEpsilon(options_.epsilon);
    double largest = 0.0;
    std::array<double, 4> axis{};
    bool holds = true;
    for (int ch = 0; ch < 3; ++ch) {
        const PartSum sum = sumParts(ls, scene, ch);
        largest = std::max(largest, sum.error.upper());
        for (int i = 0; i < 4; ++i) axis[i] = std::max(axis[i], sum.axis[i].upper());
        if (!options_.unsafeSkipNonlinearity &&
            !channelWithinTolerance(sum.error.upper(), sum.lower.lower(), epsilon))
            holds = false;
    }
    in.bound = largest;
    in.axisError = axis;
    return holds;
}

bool InterpRenderer::reweightTextured(Interpolant& in, const Scene& scene) const {
    LightSplit& ls = *in.lightSplit;
    TexturedSamples& t = *in.textured;
    if (!ls.weight)
        return false;
    LightSplit::Weight& w = *ls.weight;
    const auto& before = scene_->lights();
    const auto& after = scene.lights();
    // The samples: W' = W + (a' − a) + Σ (c'_l − c_l)·W_l (the root's own ambient term is
    // in W) and S' = S + (a' − a) ⊙ A + Σ (c'_l − c_l) ⊙ U_l (the deeper nodes' is in S).
    const Color ambient = scene.settings().ambient - scene_->settings().ambient;
    if (ambient != Color(0.0)) {
        moveSamples(
            t.weight, ambient, [](int) { return Color(1.0); }, Color(0.0), w.debt);
        moveSamples(
            t.rest, ambient, [&](int) { return ls.ambientUnit; }, ls.ambientSlack, ls.debt);
    }
    w.ambient = scene.settings().ambient;
    forEachColourChange(ls, before, after, [&](size_t j, const Color& delta) {
        auto weight = [&](int k) { return Color(w.unit[j][k]); };
        auto unit = [&](int k) { return ls.unit[j][k]; };
        moveSamples(t.weight, delta, weight, tracedError(weight), w.debt);
        moveSamples(t.rest, delta, unit, tracedError(unit), ls.debt);
    });
    for (int k = 0; k < 16; ++k)
        in.radiance[k] = t.texture->lookup(t.uv[k]) * t.tint * t.weight[k] + t.rest[k];
    // The parts of the bound for W and S, per channel, each a sum over the lights in
    // outward-rounded interval arithmetic; the (u,v) parts do not depend on the lights.
    TextureBoundParts& p = t.parts;
    for (int ch = 0; ch < 3; ++ch) {
        Interval wError(0.0), wLower(w.ambient[ch]), wUpper(w.ambient[ch]);
        std::array<Interval, 4> wAxis;
        for (size_t j = 0; j < ls.lights.size(); ++j) {
            const Interval c(after[size_t(ls.lights[j])].color[ch]);
            const LightSplit::WeightPart& wp = w.parts[j];
            wError = wError + c * Interval(wp.error);
            wLower = wLower + c * Interval(wp.lower);
            wUpper = wUpper + c * Interval(wp.upper);
            for (int i = 0; i < 4; ++i) wAxis[i] = wAxis[i] + c * Interval(wp.axis[i]);
        }
        const PartSum s = sumParts(ls, scene, ch);  // S = R + a ⊙ A + Σ c_l ⊙ U_l
        p.wError[ch] = (wError + Interval(w.debt[ch])).upper();
        p.wLower[ch] = wLower.lower();
        p.wUpper[ch] = wUpper.upper();
        p.sError[ch] = s.error.upper();
        p.sLower[ch] = s.lower.lower();
        for (int i = 0; i < 4; ++i) {
            p.wAxis[ch][i] = wAxis[i].upper();
            p.sAxis[ch][i] = s.axis[i].upper();
        }
    }
    return boundTextured(in);
}

bool InterpRenderer::retint(Interpolant& in, const Scene& scene, const SceneChange& change) const {
    TexturedSamples& t = *in.textured;
    const int material = t.material >= 0 ? change.materialMap[size_t(t.material)] : -1;
    if (material < 0)
        return false;
    const Material& m = scene.materials()[size_t(material)];
    if (m.texture < 0)
        return false;
    t.texture = &scene.textures()[size_t(m.texture)];
    t.tint = m.diffuse;
    t.material = material;
    return boundTextured(in);
}

bool InterpRenderer::boundTextured(Interpolant& in) const {
    TexturedSamples& t = *in.textured;
    const TextureBound b = boundTexture(t.parts, *t.texture, t.tint);
    if (!b.ok)
        return false;
    const double epsilon = boundEpsilon(options_.epsilon);
    for (int ch = 0; ch < 3; ++ch)
        if (!options_.unsafeSkipNonlinearity &&
            !channelWithinTolerance(b.error[ch], b.lower[ch], epsilon))
            return false;
    in.bound = std::max({b.error[0], b.error[1], b.error[2]});
    in.axisError = b.axisError;
    return true;
}

EditStats InterpRenderer::applyEdit(const Scene& scene, const SceneChange& change) {
    const auto start = std::chrono::steady_clock::now();
    indexDependencies();  // a cancelled or interrupted frame may have left some unindexed
    EditStats st;
    st.kind = change.kind();
    st.reset = change.resetsEverything();
    st.alive = liveDeps_;
    if (change.objectMap.size() != trees_.size())
        throw Error("applyEdit: the change was not made against this renderer's scene");

    // 1. Find the affected interpolants: 1 = drop, 2 = re-weight, 3 = retint (a textured
    // root whose object's materials changed only in ρ_d, and nothing else of its tree).
    std::vector<std::uint8_t> verdict(deps_.size(), 0);
    if (st.reset) {
        for (size_t e = 0; e < deps_.size(); ++e) verdict[e] = deps_[e].alive ? 1 : 0;
    } else if (change.any()) {
        std::vector<bool> objectChanged(trees_.size());
        for (size_t i = 0; i < trees_.size(); ++i)
            objectChanged[i] = change.objectMap[i] < 0 || change.shadingChanged[i];
        for (size_t e = 0; e < deps_.size(); ++e) {
            const Dependency& d = deps_[e];
            if (!d.alive)
                continue;
            // A ray that leaves the scene brings the background.
            if (change.backgroundChanged && d.seesBackground) {
                verdict[e] = 1;
                continue;
            }
            for (int o : d.objects) {
                if (!objectChanged[size_t(o)])
                    continue;
                const bool tint = o == d.object && d.rootObjectOnce &&
                                  change.objectMap[size_t(o)] >= 0 &&
                                  change.diffuseOnly[size_t(o)] && d.cell->payload()->textured;
                verdict[e] = tint && verdict[e] != 1 ? 3 : 1;
            }
            // A light's colour, or the ambient colour (in every hit's local shading): both
            // re-weight.
            auto recoloured = [&] {
                if (verdict[e] == 0)
                    verdict[e] = options_.reweightLights && d.cell->payload()->lightSplit ? 2 : 1;
                else if (verdict[e] == 3)
                    verdict[e] = 1;  // not both at once
            };
            for (int l : d.lights)
                if (change.lights[size_t(l)] != SceneChange::LightChange::None)
                    recoloured();
            if (change.ambientChanged)
                recoloured();
        }
        // Where geometry changed: the segment tree gives the candidates, their shafts decide.
        for (const Bounds3& region : change.regions)
            segmentTree_.query(region, [&](const SegmentTree::Item& it) {
                const Dependency& d = deps_[it.entry];
                if (verdict[it.entry] == 1 || !d.alive || d.generation != it.generation)
                    return;
                ++st.segmentTests;
                if (d.segments[it.segment].mayIntersect(region))
                    verdict[it.entry] = 1;
            });
    }
    st.findMs = msSince(start);
    editedSinceFrame_ = editedSinceFrame_ || change.any();

    // 2. Re-weight or retint them, each interpolant on its own (in parallel: a textured
    // one's bound looks at its texels), then drop the rest (dropping releases the entry, so
    // collect first).
    std::vector<std::uint32_t> drop;
    std::vector<bool> retinted(deps_.size(), false);
    parallelFor(std::size_t(0), verdict.size(), [&](std::size_t e) {
        if (verdict[e] != 2 && verdict[e] != 3)
            return;
        auto* in = const_cast<Interpolant*>(deps_[e].cell->payload());
        if (verdict[e] == 2 ? reweight(*in, scene) : retint(*in, scene, change))
            verdict[e] += 2;  // 4: re-weighted, 5: retinted
    });
    for (size_t e = 0; e < verdict.size(); ++e) {
        if (verdict[e] >= 4) {
            auto* in = const_cast<Interpolant*>(deps_[e].cell->payload());
            in->revision = revisions_.fetch_add(1, std::memory_order_relaxed) + 1;
            ++(verdict[e] == 4 ? st.reweighted : st.retinted);
            retinted[e] = verdict[e] == 5;
        } else if (verdict[e]) {
            drop.push_back(std::uint32_t(e));
        }
    }
    for (std::uint32_t e : drop) {
        const Dependency& d = deps_[e];
        trees_[size_t(d.object)]->trees[size_t(d.fp)]->evictPayload(*d.cell);
    }
    st.invalidated = drop.size();

    // The pixel cache (before the renderer moves onto the new scene: it needs the old lights).
    const auto pixelsStart = std::chrono::steady_clock::now();
    st.pixelsKept = invalidatePixels(change, scene);
    st.pixelsMs = msSince(pixelsStart);

    // 3. The last frame's cells that keep their interpolant stay for reprojection, in the
    // order of their new object indices (and within a tree the old lattice order).
    std::vector<CoveredCell> kept;
    for (const CoveredCell& c : lastCells_) {
        const int to = change.objectMap[size_t(c.object)];
        const Interpolant* in = c.cell->payload();
        if (to >= 0 && in && in->valid)
            kept.push_back({to, c.fp, c.cell});
    }
    std::stable_sort(kept.begin(), kept.end(), [](const CoveredCell& a, const CoveredCell& b) {
        return a.object != b.object ? a.object < b.object : a.fp < b.fp;
    });
    lastCells_ = std::move(kept);
    st.lastCellsKept = lastCells_.size();

    // 4. Samples: a sample of an invalid cell proved nothing about the edit, so none is
    // trusted; nor their ray trees, which name objects by their old indices. Only builds ask
    // for samples, and a frame that reuses pixels builds nothing, so they go before the next
    // frame that builds (dropStaleSamples): an edit with the camera still does not wait for
    // them. The changed objects' samples go now, with their trees.
    bool remapped = false;
    for (size_t i = 0; i < trees_.size(); ++i) remapped = remapped || change.objectMap[i] != int(i);
    samplesStale_ =
        samplesStale_ || change.any() || remapped || trees_.size() != scene.objects().size();
    for (size_t i = 0; i < trees_.size(); ++i)
        if (change.objectMap[i] < 0)
            for (auto& cache : trees_[i]->samples) evictSamples(*cache);
    unlistSamples();  // the maps just emptied go off the list before step 5 drops them

    // 5. The trees move to their objects' new indices; changed objects' trees go whole.
    std::vector<std::unique_ptr<ObjectTrees>> moved(scene.objects().size());
    for (size_t i = 0; i < trees_.size(); ++i) {
        const int to = change.objectMap[i];
        if (to >= 0)
            moved[size_t(to)] = std::move(trees_[i]);
        else
            ++st.treesDropped;
    }
    trees_.clear();  // the changed objects' trees: their interpolants release their entries
    for (size_t e = 0; e < deps_.size(); ++e) {
        Dependency& d = deps_[e];
        if (!d.alive)
            continue;
        d.object = change.objectMap[size_t(d.object)];
        for (int& o : d.objects) o = change.objectMap[size_t(o)];
        // Textured interpolants point at the scene's texture and material (unchanged, or
        // they'd be gone; a retinted one points at the new scene's already).
        auto* in = const_cast<Interpolant*>(d.cell->payload());
        if (in->textured && !(e < retinted.size() && retinted[e])) {
            const int t = int(in->textured->texture - scene_->textures().data());
            in->textured->texture = &scene.textures()[size_t(change.textureMap[size_t(t)])];
            int& material = in->textured->material;
            material = material >= 0 ? change.materialMap[size_t(material)] : -1;
        }
    }

    // 6. The renderer's view of the scene; new objects get fresh trees.
    scene_ = &scene;
    tracer_.emplace(scene);
    bvh_ = ObjectBvh(scene);
    bounder_.emplace(scene, bvh_);
    for (size_t j = 0; j < moved.size(); ++j)
        if (!moved[j])
            moved[j] = makeTrees(scene.objects()[j]);
    trees_ = std::move(moved);
    clockHand_ = 0;
    st.applyMs = msSince(start);
    return st;
}

}  // namespace irt
