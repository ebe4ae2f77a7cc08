// SPDX-License-Identifier: MIT
//
// An allocator for node-based containers (the unique-ray memo's hash map, SPEC 6 and 7)
// whose memory must be accounted exactly: single objects go to a BlockPool of their size
// (the map's nodes), arrays (the map's bucket segments) to the heap, counted byte for byte.
// ArenaAllocator<T> is the standard-allocator face of a NodeArena; with no arena it is
// std::allocator.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <new>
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
    BlockPool& pool(std::size_t bytes, std::size_t alignment) {
        std::lock_guard lock(mutex_);
        for (const auto& p : pools_)
            if (p.bytes == bytes && p.alignment == alignment)
                return *p.pool;
        pools_.push_back({bytes, alignment, std::make_unique<BlockPool>(bytes, alignment)});
        return *pools_.back().pool;
    }
    std::size_t sum(std::size_t (BlockPool::*f)() const) const {
        std::lock_guard lock(mutex_);
        std::size_t n = 0;
        for (const auto& p : pools_) n += ((*p.pool).*f)();
        return n;
    }

    struct Pool {
        std::size_t bytes, alignment;
        std::unique_ptr<BlockPool> pool;
    };
    mutable std::mutex mutex_;
    std::vector<Pool> pools_;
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
