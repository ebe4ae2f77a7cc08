// SPDX-License-Identifier: MIT
//
// The interpolant renderer's cache memory (SPEC 7): exact accounting of its block pools,
// the frame stamps, and the sweep between frames that keeps the cache under its cap
// (interp_renderer.h, "Memory").
#include <algorithm>
#include <atomic>
#include <chrono>

#include "interp/interp_renderer.h"

namespace irt {

void InterpRenderer::InterpolantDelete::operator()(Interpolant* p) const {
    if (p->textured)
        renderer->texturedBytes_.fetch_sub(sizeof(TexturedSamples), std::memory_order_relaxed);
    if (p->lightSplit)
        renderer->texturedBytes_.fetch_sub(p->lightSplit->bytes(), std::memory_order_relaxed);
    if (p->dependency)
        renderer->releaseDependency(p->dependency);
    p->~Interpolant();
    renderer->interpolantPool_.deallocate(p);
}

void InterpRenderer::beginFrame() {
    ++frame_;
}

std::size_t InterpRenderer::cellAndInterpolantLiveBytes() const {
    return cells16_.liveBytes() + cells4_.liveBytes() + interpolantPool_.liveBytes() +
           texturedBytes_.load(std::memory_order_relaxed);
}

std::size_t InterpRenderer::sampleHeapBytes() const {
    return sampleArena_.arrayBytes() + occluderBytes_.load(std::memory_order_relaxed);
}

std::size_t InterpRenderer::dependencyLiveBytes() const {
    return dependencyBytes_.load(std::memory_order_relaxed) + segmentTree_.bytes() +
           pixels_.bytes();
}

CacheMemory InterpRenderer::memory() const {
    CacheMemory m;
    m.cells.live = cells16_.liveBytes() + cells4_.liveBytes();
    m.cells.reserved = cells16_.reservedBytes() + cells4_.reservedBytes();
    const std::size_t textured = texturedBytes_.load(std::memory_order_relaxed);
    m.interpolants.live = interpolantPool_.liveBytes() + textured;
    m.interpolants.reserved = interpolantPool_.reservedBytes() + textured;
    const std::size_t heap = sampleHeapBytes();
    m.samples.live = sampleArena_.liveNodeBytes() + heap;
    m.samples.reserved = sampleArena_.reservedNodeBytes() + heap;
    m.rayTrees.live = m.rayTrees.reserved = rayTrees_->bytes();
    m.dependencies.live = m.dependencies.reserved = dependencyLiveBytes();
    return m;
}

std::size_t InterpRenderer::compactRayTrees() {
    const std::size_t before = rayTrees_->size();
    auto fresh = std::make_unique<RayTreeTable>();
    RayTreeCopier copy(*fresh);
    for (const ListedSamples& l : listedSamples_)
        l.cache().forEachSample([&](Sample& s) { s.tree = copy(s.tree); });
    rayTrees_ = std::move(fresh);
    return before - rayTrees_->size();
}

void InterpRenderer::unlistSamples() {
    // The survivors go into a fresh list that is swapped in (no throw), and only then are
    // the emptied caches' flags cleared: a throw on the way leaves the old list whole.
    tbb::concurrent_vector<ListedSamples> keep;
    std::vector<ListedSamples> emptied;
    for (const ListedSamples& l : listedSamples_) {
        if (l.cache().size() == 0)
            emptied.push_back(l);
        else
            keep.push_back(l);
    }
    listedSamples_.swap(keep);
    for (const ListedSamples& l : emptied)
        l.trees->listed[size_t(l.fp)].store(false, std::memory_order_relaxed);
}

MemoryFrameStats InterpRenderer::finishFrame() {
    indexDependencies();  // every frame, cap or not: not the sweep's time
    const auto start = std::chrono::steady_clock::now();
    MemoryFrameStats st;
    st.limit = options_.memoryLimitBytes;
    st.after = memory();
    st.peakLive = st.after.live();
    if (st.limit == 0 || st.peakLive <= st.limit)
        return st;
    st.swept = true;
    std::size_t fixed = 0;  // samples and ray trees, once they have been swept
    auto underCap = [&] {
        return fixed + dependencyLiveBytes() + cellAndInterpolantLiveBytes() <= st.limit;
    };
    auto onEvict = [&](const Sample& s) {
        occluderBytes_.fetch_sub(s.heapBytes(), std::memory_order_relaxed);
    };

    // One pass evicts what no frame touched since frame `oldest`. The first takes what
    // evictAge frames left alone; while the cache is still over the cap, a second takes
    // whatever the frame just rendered did not touch. The age orders what goes first; the
    // cap holds unless this one frame's own cells and interpolants exceed it.
    auto pass = [&](std::uint32_t oldest) {
        st.sweptToAge = frame_ + 1 - oldest;
        // Samples first: after its builds a sample is needed only by a neighbour's build,
        // and costs at most one ray to bring back, less than any interpolant. All of them
        // that are old, in the caches that hold any (listedSamples_): a scan that stopped at
        // the cap would leave the maps full, to be scanned again next frame. (Every sample
        // is stamped ≥ 1: none is older than 1.)
        const std::uint64_t evictedBefore = st.evictedSamples;
        if (oldest > 1) {
            // One cache after another on this thread: two threads freeing into the one
            // sample pool and into each other's malloc arenas spent longer waiting than
            // freeing, and a scan on one core and the frees on another missed twice.
            for (const ListedSamples& l : listedSamples_)
                st.evictedSamples += l.cache().evictUnusedSince(oldest, onEvict);
            unlistSamples();
        }
        fixed = sampleArena_.liveNodeBytes() + sampleHeapBytes() + rayTrees_->bytes();
        evictedSinceCompaction_ += st.evictedSamples - evictedBefore;

        // Then the clock over whole cell blocks: tree by tree from where the last sweep
        // stopped, each tree's blocks children first, so that a block freed makes its parent
        // a leaf before the parent's own block is looked at. The order is the trees' (not
        // the pools'), so what is evicted does not depend on allocation order or threads.
        auto visit = [&](auto& self, Tree& tree, Cell& parent) -> bool {
            const int n = parent.childCount();
            Cell* block = parent.child(0);
            for (int k = 0; k < n; ++k)
                if (!block[k].isLeaf() && self(self, tree, block[k]))
                    return true;
            bool allOld = true;
            for (int k = 0; k < n; ++k)
                allOld = allOld && block[k].isLeaf() && block[k].lastTouched() < oldest;
            if (allOld) {
                for (int k = 0; k < n; ++k) st.evictedInterpolants += block[k].payload() ? 1 : 0;
                st.evictedCells += tree.evictChildren(parent);
            } else {
                for (int k = 0; k < n; ++k)
                    if (block[k].isLeaf() && block[k].lastTouched() < oldest)
                        st.evictedInterpolants += tree.evictPayload(block[k]) ? 1 : 0;
            }
            return underCap();
        };
        const std::size_t linetrees = trees_.size() * 6;
        for (std::size_t step = 0; step < linetrees && !underCap(); ++step) {
            const std::size_t t = (clockHand_ + step) % linetrees;
            Tree& tree = *trees_[t / 6]->trees[t % 6];
            if (!tree.root().isLeaf() && visit(visit, tree, tree.root())) {
                clockHand_ = t;
                break;
            }
        }

        // Last, the ray trees that only evicted samples pointed to: the live ones move to a
        // fresh table. That walks every live sample (milliseconds) to free a table that is
        // about 1% of the cache, so it waits until the table has doubled since it was last
        // compacted, unless nothing else brought the cache under the cap.
        const std::size_t treeBytes = rayTrees_->bytes();
        if (evictedSinceCompaction_ > 0 && (!underCap() || treeBytes > 2 * compactedTreeBytes_)) {
            st.freedRayTrees += compactRayTrees();
            evictedSinceCompaction_ = 0;
            compactedTreeBytes_ = rayTrees_->bytes();
            fixed = sampleArena_.liveNodeBytes() + sampleHeapBytes() + compactedTreeBytes_;
        }
    };
    // Stamps below `oldest` are at least that many frames old; this frame's are frame_.
    const std::uint32_t age = std::min(std::uint32_t(std::max(options_.evictAge, 1)), frame_);
    pass(frame_ + 1 - age);
    if (!underCap() && age > 1)
        pass(frame_);
    st.after = memory();
    st.sweepMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return st;
}

CacheCensus InterpRenderer::census() const {
    CacheCensus c;
    for (const auto& o : trees_)
        for (const auto& tree : o->trees)
            tree->forEachCell([&](const Cell& cell) {
                if (const Interpolant* in = cell.payload()) {
                    ++c.payloads;
                    c.textured += in->textured ? 1 : 0;
                    c.splitBytes += in->lightSplit ? in->lightSplit->bytes() : 0;
                }
                const int n = cell.childCount();
                (n == 16 ? c.blocks16 : c.blocks4) += n ? 1 : 0;
            });
    c.cellBytes = (16 * c.blocks16 + 4 * c.blocks4) * sizeof(Cell);
    c.interpolantBytes =
        c.payloads * sizeof(Interpolant) + c.textured * sizeof(TexturedSamples) + c.splitBytes;
    return c;
}

}  // namespace irt
