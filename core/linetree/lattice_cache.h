// SPDX-License-Identifier: MIT
//
// The unique-ray memo of SPEC 6. A cell's 16 extremal rays are keyed by their exact lattice
// coordinates in the cell's linetree (Linetree::Cell::latticeCorner), so a corner shared by
// a parent, its children and their siblings is traced once: a child reuses 4 of its
// parent's rays in a four-way split, 1 in a 16-way split, and siblings share up to 8. One
// cache belongs to one linetree (one face pair of one object), so the key needs no face
// pair.
//
// Concurrency. getOrCompute calls `compute` exactly once per key, even when many threads
// ask for the same key at once. The map (oneTBB's concurrent_hash_map; its nodes never
// move) holds one entry per key, its locks held only to find or insert the entry. The
// entry's state goes empty → busy → ready: the caller whose compare-and-swap takes it to
// busy runs compute, outside any map lock; the others block in std::atomic::wait, and the
// release store of "ready" publishes the value to them. If compute throws, the exception
// reaches its caller, the entry is empty again and one waiting or later caller computes
// it with its own compute. (Not std::call_once: with an exception it deadlocks under
// ThreadSanitizer's pthread_once.) Entries are removed or moved only by the calls that
// must not overlap any other (eviction, clear), so returned references stay valid until
// one of those. compute must not ask the same cache for the same key.
//
// Memory (SPEC 7). Given a NodeArena, the map's nodes (entry and sample inline) come from
// its block pools and its bucket arrays are counted, so the memo's bytes are exact. A
// request may carry a frame stamp; evictUnusedSince drops the entries not asked for since
// a frame, between frames (it must not overlap any other call; references to dropped
// samples die with them, and a map it leaves sparse is rebuilt to give back its buckets,
// which moves the surviving samples too).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <oneapi/tbb/concurrent_hash_map.h>

#include "memory/node_arena.h"

namespace irt {

/// A lattice point of a linetree: one integer per ray coordinate axis.
using LatticeKey = std::array<std::uint32_t, 4>;

/// The hash and equality oneTBB's concurrent_hash_map asks for.
struct LatticeKeyHashCompare {
    static std::size_t hash(const LatticeKey& k) {
        // Lattice values use 21 bits; mix two words with SplitMix64's finaliser.
        std::uint64_t h =
            (std::uint64_t(k[0]) | std::uint64_t(k[1]) << 21 | std::uint64_t(k[2]) << 42) ^
            (std::uint64_t(k[3]) * 0x9e3779b97f4a7c15ull);
        h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
        h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
        return std::size_t(h ^ (h >> 31));
    }
    /// Word by word: std::array's == calls memcmp, 6% of a build's time in the walk's profile.
    static bool equal(const LatticeKey& a, const LatticeKey& b) {
        return ((a[0] ^ b[0]) | (a[1] ^ b[1]) | (a[2] ^ b[2]) | (a[3] ^ b[3])) == 0;
    }
};

template <typename Sample>
class LatticeCache {
public:
    LatticeCache() = default;
    /// Nodes from `arena` (which must outlive the cache); null: the standard allocator.
    explicit LatticeCache(NodeArena* arena) : map_(typename Map::allocator_type(arena)) {}
    LatticeCache(const LatticeCache&) = delete;
    LatticeCache& operator=(const LatticeCache&) = delete;

    /// The sample of `key`, computing it with compute() (which returns a Sample) on the
    /// first request. Thread-safe; compute runs once per key. A non-zero frame stamps
    /// the entry as used in that frame.
    template <typename F>
    const Sample& getOrCompute(const LatticeKey& key, F&& compute, std::uint32_t frame = 0) {
        const Entry& e = entry(key);
        stamp(e, frame);
        std::uint8_t state = e.state.load(std::memory_order_acquire);
        while (state != kReady) {
            if (state == kBusy) {
                e.state.wait(kBusy, std::memory_order_acquire);
                state = e.state.load(std::memory_order_acquire);
            } else if (e.state.compare_exchange_weak(state, kBusy, std::memory_order_acquire)) {
                try {
                    e.value.emplace(compute());
                } catch (...) {
                    e.state.store(kEmpty, std::memory_order_release);
                    e.state.notify_all();
                    throw;
                }
                e.state.store(kReady, std::memory_order_release);
                e.state.notify_all();
                misses_.fetch_add(1, std::memory_order_relaxed);
                return *e.value;
            }
        }
        hits_.fetch_add(1, std::memory_order_relaxed);
        return *e.value;
    }

    /// The sample of `key` if it has been computed, else null (never waits).
    const Sample* find(const LatticeKey& key, std::uint32_t frame = 0) const {
        typename Map::const_accessor acc;
        if (!map_.find(acc, key) || acc->second.state.load(std::memory_order_acquire) != kReady)
            return nullptr;
        stamp(acc->second, frame);
        return &*acc->second.value;
    }

    /// Drops every entry last stamped before frame `oldest` (unstamped entries included),
    /// calling onEvict(sample) for each computed one first; returns how many were dropped.
    /// A map left sparse is rebuilt, so the survivors may move: no reference into the cache
    /// outlives the call. Must not run concurrently with any other call.
    template <typename F>
    std::size_t evictUnusedSince(std::uint32_t oldest, F&& onEvict) {
        std::vector<LatticeKey> old;
        for (auto it = map_.begin(); it != map_.end(); ++it)
            if (it->second.stamp.load(std::memory_order_relaxed) < oldest)
                old.push_back(it->first);
        if (old.empty())
            return 0;
        if (old.size() == map_.size())
            return evictAll(onEvict);  // every segment but the embedded one goes
        // Key by key: a rebuild would move (allocate and free) every survivor too.
        for (const LatticeKey& k : old) {
            typename Map::accessor acc;
            if (!map_.find(acc, k))
                continue;
            if (acc->second.state.load(std::memory_order_relaxed) == kReady)
                onEvict(*acc->second.value);
            map_.erase(acc);
        }
        shrink();
        return old.size();
    }

    /// Calls f(sample) on every computed sample; f may change it in place (say, to point it
    /// into a compacted table). Must not run concurrently with any other call.
    template <typename F>
    void forEachSample(F&& f) {
        for (auto it = map_.begin(); it != map_.end(); ++it)
            if (it->second.state.load(std::memory_order_relaxed) == kReady)
                f(*it->second.value);
    }

    /// Keys held (including any whose first compute threw).
    std::size_t size() const { return map_.size(); }
    /// Requests answered from the memo.
    std::size_t hits() const { return hits_.load(std::memory_order_relaxed); }
    /// Requests that computed their sample.
    std::size_t misses() const { return misses_.load(std::memory_order_relaxed); }
    /// Approximate memory held: per key, the entry, the key and the list node's links,
    /// plus the bucket array (heap memory a Sample owns is not counted).
    std::size_t bytes() const {
        return sizeof(*this) + size() * (sizeof(Entry) + sizeof(LatticeKey) + 4 * sizeof(void*));
    }
    /// Drops every entry, calling onEvict(sample) for each computed one first; returns how
    /// many were dropped (evictUnusedSince for all, without erasing key by key). Must not
    /// run concurrently with any other call.
    template <typename F>
    std::size_t evictAll(F&& onEvict) {
        for (auto it = map_.begin(); it != map_.end(); ++it)
            if (it->second.state.load(std::memory_order_relaxed) == kReady)
                onEvict(*it->second.value);
        const std::size_t n = map_.size();
        map_.clear();
        return n;
    }
    /// Drops every entry; must not run concurrently with any other call.
    void clear() {
        map_.clear();
        hits_.store(0, std::memory_order_relaxed);
        misses_.store(0, std::memory_order_relaxed);
    }

private:
    static constexpr std::uint8_t kEmpty = 0, kBusy = 1, kReady = 2;
    /// Created empty under the map's lock, filled once outside it by the thread that moves
    /// state from kEmpty to kBusy (hence mutable: the map hands out const entries).
    struct Entry {
        mutable std::atomic<std::uint8_t> state{kEmpty};  ///< kReady: value is set
        mutable std::atomic<std::uint32_t> stamp{0};      ///< the last frame that asked
        mutable std::optional<Sample> value;
    };
    // The standard allocator (or block pools) rather than TBB's, which may be tbbmalloc:
    // keeps ThreadSanitizer's view of the memory exact.
    using Map = tbb::concurrent_hash_map<LatticeKey, Entry, LatticeKeyHashCompare,
                                         ArenaAllocator<std::pair<const LatticeKey, Entry>>>;

    /// Gives back the bucket array of a map that eviction left sparse: the map never shrinks
    /// by itself, and its arrays would keep evicted entries' memory alive. A map of n keys
    /// grows to at least max(n, 256) buckets (TBB's first segment past the embedded ones;
    /// 2 embedded ones serve n ≤ 2), so it is rebuilt when it holds more than twice that.
    void shrink() {
        const std::size_t n = map_.size();
        const std::size_t fresh = n <= 2 ? 2 : std::max<std::size_t>(256, std::bit_ceil(n));
        if (map_.bucket_count() > 2 * fresh)
            rebuild([](const Entry&) { return true; });
    }

    /// Moves the entries that keep(entry) accepts into a fresh map and drops the old one with
    /// the rest (an empty result clears the map: every segment but the embedded one goes).
    template <typename Keep>
    void rebuild(Keep&& keep) {
        Map fresh(map_.get_allocator());
        for (auto it = map_.begin(); it != map_.end(); ++it) {
            if (!keep(it->second))
                continue;
            typename Map::accessor acc;
            fresh.insert(acc, it->first);
            Entry& e = acc->second;
            e.state.store(it->second.state.load(std::memory_order_relaxed),
                          std::memory_order_relaxed);
            e.stamp.store(it->second.stamp.load(std::memory_order_relaxed),
                          std::memory_order_relaxed);
            e.value = std::move(it->second.value);
        }
        map_.swap(fresh);
    }

    /// Raises e's stamp to frame (a load first: most requests find it already there).
    static void stamp(const Entry& e, std::uint32_t frame) {
        if (frame != 0 && e.stamp.load(std::memory_order_relaxed) < frame)
            e.stamp.store(frame, std::memory_order_relaxed);
    }

    /// The entry of key, inserted empty if missing. The accessor (a read lock on the
    /// element) is released on return; the entry itself stays put while the map lives.
    const Entry& entry(const LatticeKey& key) {
        typename Map::const_accessor acc;
        if (!map_.find(acc, key))
            map_.insert(acc, key);
        return acc->second;
    }

    Map map_;
    std::atomic<std::size_t> hits_{0}, misses_{0};
};

}  // namespace irt
