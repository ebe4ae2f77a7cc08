// SPDX-License-Identifier: MIT
//
// An allocator for node-based containers (the unique-ray memo's hash map, SPEC 6 and 7)
// whose memory must be accounted exactly: single objects go to a BlockPool of their size
// (the map's nodes), arrays (the map's bucket segments) to the heap, counted byte for byte.
// ArenaAllocator<T> is the standard-allocator face of a NodeArena; with no arena it is
// std::allocator.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <vector>

#include "memory/block_pool.h"

namespace irt {

class NodeArena {
public:
    NodeArena() = default;
    NodeArena(const NodeArena&) = delete;
    NodeArena& operator=(const NodeArena&) = delete;

    /// One object of `bytes`, from the pool of that size. Thread-safe.
    void* allocateNode(std::size_t bytes, std::size_t alignment) {
        return pool(bytes, alignment).allocate();
    }
    void deallocateNode(void* p, std::size_t bytes, std::size_t alignment) {
        pool(bytes, alignment).deallocate(p);
    }
    /// An array, from the heap, counted in arrayBytes(). Thread-safe.
    void* allocateArray(std::size_t bytes, std::size_t alignment) {
        void* p = ::operator new(bytes, std::align_val_t(alignment));
        arrays_.fetch_add(bytes, std::memory_order_relaxed);
        return p;
    }
    void deallocateArray(void* p, std::size_t bytes, std::size_t alignment) {
        ::operator delete(p, std::align_val_t(alignment));
        arrays_.fetch_sub(bytes, std::memory_order_relaxed);
    }

    /// Bytes of the slabs of every node pool.
    std::size_t reservedNodeBytes() const { return sum(&BlockPool::reservedBytes); }
    std::size_t liveNodeBytes() const { return sum(&BlockPool::liveBytes); }
    /// Bytes of the arrays allocated and not yet freed.
    std::size_t arrayBytes() const { return arrays_.load(std::memory_order_relaxed); }

private:
    static constexpr int kMaxPools = 8;

    /// The pool of that size, made on first use. The pools made so far are published by
    /// count_ (release), and an entry never changes once published, so finding one takes no
    /// lock: every node allocation asks.
    BlockPool& pool(std::size_t bytes, std::size_t alignment) {
        const int known = count_.load(std::memory_order_acquire);
        for (int i = 0; i < known; ++i)
            if (pools_[i].bytes == bytes && pools_[i].alignment == alignment)
                return *pools_[i].pool;
        std::lock_guard lock(mutex_);
        const int n = count_.load(std::memory_order_relaxed);
        for (int i = known; i < n; ++i)
            if (pools_[i].bytes == bytes && pools_[i].alignment == alignment)
                return *pools_[i].pool;
        if (n == kMaxPools)
            throw std::length_error("NodeArena: more node sizes than it has pools for");
        pools_[n] = {bytes, alignment, std::make_unique<BlockPool>(bytes, alignment)};
        count_.store(n + 1, std::memory_order_release);
        return *pools_[n].pool;
    }
    std::size_t sum(std::size_t (BlockPool::*f)() const) const {
        const int n = count_.load(std::memory_order_acquire);
        std::size_t total = 0;
        for (int i = 0; i < n; ++i) total += ((*pools_[i].pool).*f)();
        return total;
    }

    struct Pool {
        std::size_t bytes = 0, alignment = 0;
        std::unique_ptr<BlockPool> pool;
    };
    std::mutex mutex_;  ///< held to add a pool
    std::array<Pool, kMaxPools> pools_;
    std::atomic<int> count_{0};  ///< pools_[0, count_) are made
    std::atomic<std::size_t> arrays_{0};
};

template <typename T>
class ArenaAllocator {
public:
    using value_type = T;

    ArenaAllocator() = default;
    explicit ArenaAllocator(NodeArena* arena) : arena_(arena) {}
    template <typename U>
    ArenaAllocator(const ArenaAllocator<U>& other) : arena_(other.arena()) {}

    T* allocate(std::size_t n) {
        if (!arena_)
            return std::allocator<T>().allocate(n);
        void* p = n == 1 ? arena_->allocateNode(sizeof(T), alignof(T))
                         : arena_->allocateArray(n * sizeof(T), alignof(T));
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) {
        if (!arena_)
            return std::allocator<T>().deallocate(p, n);
        if (n == 1)
            arena_->deallocateNode(p, sizeof(T), alignof(T));
        else
            arena_->deallocateArray(p, n * sizeof(T), alignof(T));
    }
    NodeArena* arena() const { return arena_; }

    template <typename U>
    bool operator==(const ArenaAllocator<U>& other) const {
        return arena_ == other.arena();
    }

private:
    NodeArena* arena_ = nullptr;
};

}  // namespace irt
