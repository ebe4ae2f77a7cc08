// SPDX-License-Identifier: MIT
//
// The 4D linetree of one face pair of one object (SPEC 2, 3, 6). The root cell is the whole
// face pair: the box lo..hi in ray coordinates (a, b, c, d). A cell is split by halving its
// front and back rectangles, either on all four axes (16 children) or on the a and c axes
// or the b and d axes (the four-way split, 4 children). A lookup walks from the root by
// interval tests to the leaf holding a ray's coordinates. Each cell has one payload slot
// (the interpolant, or whatever the renderer attaches).
//
// Lattice. Every axis of the root maps to the integers [0, 2^kLatticeBits]; a cell stores
// its integer lo/hi per axis, so a corner of a cell has an exact integer key, shared by
// the parent, the children and the siblings that have that corner (the unique-ray memo of
// SPEC 6, LatticeCache, uses it). The world coordinate of a lattice value is computed by
// one function, Linetree::toWorld (lo + (hi − lo)·idx·2^-bits, and exactly hi at the top
// end), so equal lattice values give bitwise-equal coordinates, and a child's corner is
// bitwise its parent's corner or midpoint. A split point belongs to the upper child: a
// point lies in exactly one leaf (the leaves tile the root with half-open boxes, closed at
// the root's top).
//
// Concurrency. Many threads walk one tree while some of them subdivide cells and attach
// payloads; there are no locks:
// - A cell's children are one block of 16 or 4 cells, published by a compare-and-swap of
//   the cell's atomic children pointer (release; every read is an acquire). The block is
//   fully built before the CAS, and a published cell's geometry never changes, so walking
//   (findLeaf, child, forEachLeaf) is lock-free and safe during concurrent subdivision; a
//   walker sees either no children or all of them.
// - ensureChildren creates a cell's children exactly once: the first CAS wins, a loser
//   frees its own block and uses the winner's. The first caller's split kind wins; a later
//   call with another kind returns the existing children unchanged (callers choose the
//   split deterministically from the cell, so in practice they agree; check split()).
// - The payload slot is an atomic pointer installed once by CAS (offerPayload). Payloads
//   are deterministic functions of the cell, so the loser's is simply dropped and every
//   thread sees the winner's. Payloads are immutable once installed.
// - Nothing is freed while walkers may run. Eviction (SPEC 7: evictPayload, evictChildren)
//   must not overlap any other use of the tree; the renderer runs it between frames.
//   Destroying the tree frees every cell and payload.
//
// Memory. Given LinetreeBlocks, child blocks come from two BlockPools (blocks of 16 and of
// 4 cells) instead of the heap, and payloads are destroyed by PayloadDeleter (which may
// return them to a pool of their own). Each cell has a frame stamp (touch), which the
// eviction sweep reads to find the cells no recent frame used.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "linetree/face_pair.h"
#include "memory/block_pool.h"
#include "util/error.h"

namespace irt {

/// How a cell is subdivided: not at all (a leaf), on all four axes, on a and c, on b and d.
enum class Split : std::uint8_t { None, All16, AC, BD };

/// The number of children a split makes: 0, 16, 4, 4.
constexpr int splitChildCount(Split s) {
    return s == Split::All16 ? 16 : (s == Split::None ? 0 : 4);
}

/// The axes a split halves, as a bit mask (bit i = axis i).
constexpr unsigned splitAxisMask(Split s) {
    switch (s) {
        case Split::All16:
            return 0xFu;
        case Split::AC:
            return 0x5u;
        case Split::BD:
            return 0xAu;
        default:
            return 0u;
    }
}

/// The axis that bit `bit` of a child index selects the upper half of, for split `s`:
/// All16: bit i → axis i; AC: bit 0 → a, bit 1 → c; BD: bit 0 → b, bit 1 → d.
constexpr int splitChildAxis(Split s, int bit) {
    switch (s) {
        case Split::AC:
            return 2 * bit;
        case Split::BD:
            return 2 * bit + 1;
        default:
            return bit;
    }
}

/// The index of the child of split `s` that holds x, where axis i splits at splitAt(i)
/// (x on the split goes to the upper child).
template <typename SplitAt>
int splitChildIndex(Split s, const RayCoords& x, SplitAt&& splitAt) {
    int index = 0;
    for (int bit = 0; bit < (s == Split::All16 ? 4 : 2); ++bit) {
        const int axis = splitChildAxis(s, bit);
        if (x[axis] >= splitAt(axis))
            index |= 1 << bit;
    }
    return index;
}

/// Where a linetree's child blocks come from: pools of 16-cell and 4-cell blocks (slots of
/// at least 16·sizeof(Cell) and 4·sizeof(Cell)), shared by any number of trees; null
/// pointers: the heap.
struct LinetreeBlocks {
    BlockPool* sixteen = nullptr;
    BlockPool* four = nullptr;
};

template <typename Payload, typename PayloadDeleter = std::default_delete<Payload>>
class Linetree {
public:
    static constexpr int kLatticeBits = 20;
    /// The lattice coordinate of the root's upper end on every axis.
    static constexpr std::uint32_t kLatticeSize = std::uint32_t(1) << kLatticeBits;
    /// A point of the lattice: one integer in [0, kLatticeSize] per axis.
    using Lattice = std::array<std::uint32_t, 4>;
    using PayloadPtr = std::unique_ptr<Payload, PayloadDeleter>;

    class Cell {
    public:
        Cell(const Cell&) = delete;
        Cell& operator=(const Cell&) = delete;
        ~Cell() = default;

        bool isLeaf() const { return children_.load(std::memory_order_acquire) == nullptr; }
        /// How this cell was subdivided (None for a leaf).
        Split split() const {
            const Cell* kids = children_.load(std::memory_order_acquire);
            return kids ? kids[0].createdBy_ : Split::None;
        }
        int childCount() const { return splitChildCount(split()); }
        /// Child i (bit j of i = upper half on splitChildAxis(split(), j)); null for a leaf.
        const Cell* child(int i) const {
            const Cell* kids = children_.load(std::memory_order_acquire);
            return kids ? &kids[i] : nullptr;
        }
        Cell* child(int i) {
            Cell* kids = children_.load(std::memory_order_acquire);
            return kids ? &kids[i] : nullptr;
        }
        /// The child whose box holds x (x assumed inside this cell); null for a leaf.
        const Cell* childContaining(const RayCoords& x) const {
            const Cell* kids = children_.load(std::memory_order_acquire);
            return kids ? &kids[childIndex(kids[0].createdBy_, x)] : nullptr;
        }
        Cell* childContaining(const RayCoords& x) {
            Cell* kids = children_.load(std::memory_order_acquire);
            return kids ? &kids[childIndex(kids[0].createdBy_, x)] : nullptr;
        }
        /// The world bounds of the child that would hold x if the cell were split by s,
        /// without splitting it (the cost model looks before it subdivides).
        void childBounds(Split s, const RayCoords& x, RayCoords* lo, RayCoords* hi) const {
            for (int i = 0; i < 4; ++i) {
                (*lo)[i] = worldLo(i);
                (*hi)[i] = worldHi(i);
            }
            for (int bit = 0; bit < (s == Split::All16 ? 4 : 2); ++bit) {
                const int axis = splitChildAxis(s, bit);
                const double m = tree_->toWorld(axis, mid(axis));
                (x[axis] >= m ? (*lo)[axis] : (*hi)[axis]) = m;
            }
        }
        /// Null for the root.
        const Cell* parent() const { return parent_; }
        Cell* parent() { return parent_; }
        /// The split that made this cell (None for the root).
        Split createdBy() const { return createdBy_; }
        /// Number of splits between the root and this cell.
        int depth() const { return depth_; }
        const Linetree& tree() const { return *tree_; }

        const Lattice& latticeLo() const { return lo_; }
        const Lattice& latticeHi() const { return hi_; }
        /// The lattice key of corner k (bit i of k = hi on axis i): the memo key of the
        /// extremal ray joining a front-face corner to a back-face corner.
        Lattice latticeCorner(int k) const {
            Lattice key;
            for (int i = 0; i < 4; ++i) key[i] = ((k >> i) & 1) ? hi_[i] : lo_[i];
            return key;
        }
        double worldLo(int axis) const { return tree_->toWorld(axis, lo_[axis]); }
        double worldHi(int axis) const { return tree_->toWorld(axis, hi_[axis]); }
        /// The coordinates of corner k: bitwise tree().toWorld(latticeCorner(k)).
        RayCoords corner(int k) const { return tree_->toWorld(latticeCorner(k)); }
        /// The centre of the cell: the (half-)lattice midpoint on each axis; on an axis of
        /// lattice width ≥ 2 it is bitwise the coordinate the children split at.
        RayCoords centre() const {
            RayCoords c;
            for (int i = 0; i < 4; ++i)
                c[i] = tree_->halfLatticeToWorld(i, std::uint64_t(lo_[i]) + hi_[i]);
            return c;
        }
        /// Δ_i, rounded up so that [centre − Δ, centre + Δ] covers the cell (SPEC 4.2).
        RayCoords halfWidths() const {
            const RayCoords c = centre();
            RayCoords d;
            for (int i = 0; i < 4; ++i) {
                double w = std::max(worldHi(i) - c[i], c[i] - worldLo(i));
                d[i] = std::nextafter(w, std::numeric_limits<double>::infinity());
            }
            return d;
        }
        /// Whether x lies in the closed box of the cell.
        bool contains(const RayCoords& x) const {
            for (int i = 0; i < 4; ++i)
                if (!(x[i] >= worldLo(i) && x[i] <= worldHi(i)))
                    return false;
            return true;
        }
        /// Whether `s` can split this cell: every axis it halves is at least 2 lattice
        /// units wide (so at most kLatticeBits splits per axis).
        bool canSplit(Split s) const {
            if (s == Split::None)
                return false;
            for (int i = 0; i < 4; ++i)
                if (((splitAxisMask(s) >> i) & 1) && hi_[i] - lo_[i] < 2)
                    return false;
            return true;
        }

        /// Records that frame `frame` used this cell (a relaxed load, and a store only when
        /// the stamp changes, so that the pixels of one cell do not fight over its line).
        void touch(std::uint32_t frame) const {
            if (stamp_.load(std::memory_order_relaxed) != frame)
                stamp_.store(frame, std::memory_order_relaxed);
        }
        /// The last frame that touched the cell (0: none).
        std::uint32_t lastTouched() const { return stamp_.load(std::memory_order_relaxed); }

        /// The installed payload, or null.
        const Payload* payload() const { return payload_.load(std::memory_order_acquire); }
        /// Installs p if the slot is empty and returns the installed payload (p, or the one
        /// another thread installed first, in which case p is destroyed). A null p only
        /// reads the slot.
        const Payload* offerPayload(PayloadPtr p) {
            if (!p)
                return payload();
            Payload* expected = nullptr;
            if (payload_.compare_exchange_strong(expected, p.get(), std::memory_order_acq_rel,
                                                 std::memory_order_acquire)) {
                tree_->payloads_.fetch_add(1, std::memory_order_relaxed);
                return p.release();
            }
            return expected;
        }

    private:
        friend class Linetree;
        Cell() = default;

        /// The lattice midpoint of axis i (the cell is at least 2 wide there).
        std::uint32_t mid(int i) const { return lo_[i] + (hi_[i] - lo_[i]) / 2; }
        int childIndex(Split s, const RayCoords& x) const {
            return splitChildIndex(s, x, [&](int axis) { return tree_->toWorld(axis, mid(axis)); });
        }

        Linetree* tree_ = nullptr;
        Cell* parent_ = nullptr;
        Lattice lo_{}, hi_{};
        std::uint8_t depth_ = 0;
        Split createdBy_ = Split::None;
        mutable std::atomic<std::uint32_t> stamp_{0};
        std::atomic<Cell*> children_{nullptr};
        std::atomic<Payload*> payload_{nullptr};
    };

    /// The tree of face pair fp; its root is fp.lo..fp.hi, which must be finite, lo < hi.
    explicit Linetree(const FacePair& fp, LinetreeBlocks blocks = {},
                      PayloadDeleter deleter = PayloadDeleter())
        : fp_(fp), blocks_(blocks), deleter_(std::move(deleter)) {
        const std::size_t need[2] = {16 * sizeof(Cell), 4 * sizeof(Cell)};
        const BlockPool* pools[2] = {blocks_.sixteen, blocks_.four};
        for (int k = 0; k < 2; ++k)
            if (pools[k] && pools[k]->slotBytes() < need[k])
                throw Error("Linetree: a block pool's slots are too small for its cells");
        for (int i = 0; i < 4; ++i) {
            width_[i] = fp.hi[i] - fp.lo[i];
            if (!std::isfinite(fp.lo[i]) || !std::isfinite(fp.hi[i]) || !(width_[i] > 0) ||
                !std::isfinite(width_[i]))
                throw Error("Linetree: face pair " + std::to_string(fp.index) +
                            " has an empty or non-finite extent on axis " + std::to_string(i));
        }
        root_.tree_ = this;
        root_.hi_ = {kLatticeSize, kLatticeSize, kLatticeSize, kLatticeSize};
    }
    ~Linetree() { freeBelow(root_); }
    Linetree(const Linetree&) = delete;
    Linetree& operator=(const Linetree&) = delete;

    const FacePair& facePair() const { return fp_; }
    const Cell& root() const { return root_; }
    Cell& root() { return root_; }

    /// The world coordinate of lattice value idx on axis `axis`: the one formula every
    /// cell corner goes through.
    double toWorld(int axis, std::uint32_t idx) const {
        return halfLatticeToWorld(axis, 2 * std::uint64_t(idx));
    }
    RayCoords toWorld(const Lattice& key) const {
        return {toWorld(0, key[0]), toWorld(1, key[1]), toWorld(2, key[2]), toWorld(3, key[3])};
    }

    /// The leaf holding x, or null when x is outside the root (or NaN). Lock-free.
    const Cell* findLeaf(const RayCoords& x) const {
        if (!root_.contains(x))
            return nullptr;
        const Cell* c = &root_;
        while (const Cell* next = c->childContaining(x)) c = next;
        return c;
    }
    Cell* findLeaf(const RayCoords& x) {
        return const_cast<Cell*>(static_cast<const Linetree*>(this)->findLeaf(x));
    }

    /// Gives `cell` (of this tree) children by `split` unless it has some already, and
    /// returns `cell`. Exactly one block of children is ever published per cell: the first
    /// caller's split kind wins, and a later call with a different kind leaves the
    /// existing children as they are (see cell.split()). Throws irt::Error if the cell has
    /// no children and `split` cannot split it (None, or an axis already 1 lattice unit).
    Cell& ensureChildren(Cell& cell, Split split) {
        if (cell.tree_ != this)
            throw Error("Linetree::ensureChildren: the cell belongs to another tree");
        if (cell.children_.load(std::memory_order_acquire))
            return cell;
        if (!cell.canSplit(split))
            throw Error("Linetree::ensureChildren: the cell cannot be split further");
        const int n = splitChildCount(split);
        Cell* block = allocateBlock(n);
        for (int j = 0; j < n; ++j) {
            Cell& c = block[j];
            c.tree_ = this;
            c.parent_ = &cell;
            c.lo_ = cell.lo_;
            c.hi_ = cell.hi_;
            c.depth_ = std::uint8_t(cell.depth_ + 1);
            c.createdBy_ = split;
            for (int bit = 0; bit < (n == 16 ? 4 : 2); ++bit) {
                const int axis = splitChildAxis(split, bit);
                ((j >> bit) & 1 ? c.lo_ : c.hi_)[axis] = cell.mid(axis);
            }
        }
        Cell* expected = nullptr;
        if (cell.children_.compare_exchange_strong(expected, block, std::memory_order_acq_rel,
                                                   std::memory_order_acquire))
            cells_.fetch_add(std::size_t(n), std::memory_order_relaxed);
        else
            freeBlock(block, n);
        return cell;
    }

    /// Destroys the cell's payload, if any; returns whether there was one. Eviction: must
    /// not overlap any other use of the tree.
    bool evictPayload(Cell& cell) {
        Payload* p = cell.payload_.exchange(nullptr, std::memory_order_relaxed);
        if (!p)
            return false;
        deleter_(p);
        payloads_.fetch_sub(1, std::memory_order_relaxed);
        return true;
    }
    /// Frees the cell's children (which must all be leaves) with their payloads, making it
    /// a leaf; returns the number of cells freed. Eviction: must not overlap any other use.
    std::size_t evictChildren(Cell& cell) {
        Cell* kids = cell.children_.load(std::memory_order_relaxed);
        if (!kids)
            return 0;
        const int n = splitChildCount(kids[0].createdBy_);
        for (int i = 0; i < n; ++i)
            if (!kids[i].isLeaf())
                throw Error("Linetree::evictChildren: a child has children of its own");
        for (int i = 0; i < n; ++i) evictPayload(kids[i]);
        cell.children_.store(nullptr, std::memory_order_relaxed);
        freeBlock(kids, n);
        cells_.fetch_sub(std::size_t(n), std::memory_order_relaxed);
        return std::size_t(n);
    }

    /// Cells in the tree, the root included (exact once subdividing threads are done).
    std::size_t cellCount() const { return cells_.load(std::memory_order_relaxed); }
    /// Installed payloads.
    std::size_t payloadCount() const { return payloads_.load(std::memory_order_relaxed); }
    /// Approximate memory held: the tree, its cells and sizeof(Payload) per payload (heap
    /// memory a payload owns is not counted).
    std::size_t bytes() const {
        return sizeof(*this) + (cellCount() - 1) * sizeof(Cell) + payloadCount() * sizeof(Payload);
    }

    /// Calls f(cell) for every leaf, depth first. Safe during concurrent subdivision: a
    /// cell split while the walk passes may be reported as a leaf or by its children.
    template <typename F>
    void forEachLeaf(F&& f) const {
        walk<const Cell>(&root_, [&](const Cell& c, bool leaf) {
            if (leaf)
                f(c);
        });
    }
    template <typename F>
    void forEachLeaf(F&& f) {
        walk<Cell>(&root_, [&](Cell& c, bool leaf) {
            if (leaf)
                f(c);
        });
    }
    /// Calls f(cell) for every cell, parents before children.
    template <typename F>
    void forEachCell(F&& f) const {
        walk<const Cell>(&root_, [&](const Cell& c, bool) { f(c); });
    }
    template <typename F>
    void forEachCell(F&& f) {
        walk<Cell>(&root_, [&](Cell& c, bool) { f(c); });
    }

private:
    /// lo + (hi − lo)·t with t = twice·2^-(bits+1); exactly hi at t = 1.
    double halfLatticeToWorld(int axis, std::uint64_t twice) const {
        if (twice >= 2 * std::uint64_t(kLatticeSize))
            return fp_.hi[axis];
        // twice·2^-(bits+1), exactly (a power of two; ldexp is several times slower).
        constexpr double kScale = 1.0 / double(std::uint64_t(1) << (kLatticeBits + 1));
        return fp_.lo[axis] + width_[axis] * (double(twice) * kScale);
    }

    /// Depth-first walk calling f(cell, isLeaf); each cell's children pointer is read
    /// once, so a split published meanwhile is seen consistently.
    template <typename CellT, typename F>
    static void walk(CellT* root, F&& f) {
        std::vector<CellT*> stack{root};
        while (!stack.empty()) {
            CellT* c = stack.back();
            stack.pop_back();
            auto* kids = c->children_.load(std::memory_order_acquire);
            f(*c, kids == nullptr);
            if (kids)
                for (int i = splitChildCount(kids[0].createdBy_) - 1; i >= 0; --i)
                    stack.push_back(&kids[i]);
        }
    }

    /// Storage for n (16 or 4) default-constructed cells.
    Cell* allocateBlock(int n) {
        BlockPool* pool = n == 16 ? blocks_.sixteen : blocks_.four;
        if (!pool)
            return new Cell[std::size_t(n)];
        Cell* block = static_cast<Cell*>(pool->allocate());
        for (int i = 0; i < n; ++i) new (block + i) Cell();
        return block;
    }
    void freeBlock(Cell* block, int n) {
        BlockPool* pool = n == 16 ? blocks_.sixteen : blocks_.four;
        if (!pool) {
            delete[] block;
            return;
        }
        for (int i = 0; i < n; ++i) block[i].~Cell();
        pool->deallocate(block);
    }
    /// Frees c's payload and everything below c (the destructor's work).
    void freeBelow(Cell& c) {
        if (Payload* p = c.payload_.exchange(nullptr, std::memory_order_relaxed))
            deleter_(p);
        Cell* kids = c.children_.exchange(nullptr, std::memory_order_relaxed);
        if (!kids)
            return;
        const int n = splitChildCount(kids[0].createdBy_);
        for (int i = 0; i < n; ++i) freeBelow(kids[i]);
        freeBlock(kids, n);
    }

    FacePair fp_;
    LinetreeBlocks blocks_;
    PayloadDeleter deleter_;
    RayCoords width_{};
    std::atomic<std::size_t> cells_{1};
    std::atomic<std::size_t> payloads_{0};
    Cell root_;
};

}  // namespace irt
