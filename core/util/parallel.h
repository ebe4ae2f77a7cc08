// SPDX-License-Identifier: MIT
//
// The fork-join loops of irt: oneTBB's parallel_for and task_arena::execute, except under
// ThreadSanitizer. Debian's libtbb is not instrumented, so TSan sees neither a task handed
// to another thread nor the wait for it: every task's first access to what was written
// before the loop looks like a race, and so does TBB's own handling of its task objects (a
// range split on one thread and run on another). Suppressing races under libtbb's frames
// hid all that, and with it every race in our own parallel code, whose every stack runs
// under libtbb's scheduler. So a TSan build runs the same loops on std::threads, which TSan
// sees created and joined: the same bodies over the same pieces of the range, on as many
// threads as the arena allows, and a race in a body is reported like any other.
// (docs/architecture.md, "Threads".)
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#if defined(__SANITIZE_THREAD__)
#define IRT_TSAN_THREADS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define IRT_TSAN_THREADS 1
#endif
#endif

namespace irt {

#if defined(IRT_TSAN_THREADS)
namespace detail {

/// The thread count of the innermost arenaExecute on this thread (0: none, every core).
inline int& arenaThreads() {
    thread_local int threads = 0;
    return threads;
}

/// Runs body(piece) for the pieces of `range` (split as far as it is divisible, as TBB's
/// simple partitioner would) on the caller and arenaThreads() - 1 std::threads. The first
/// exception stops the handing out of pieces and is rethrown after the join, as TBB does.
/// The pieces are handed out by a relaxed counter: TSan draws no edge through a relaxed
/// atomic, where a seq_cst one would order every piece a thread finished before another
/// thread's next claim, and hide a race between pieces that TBB could run at once.
template <typename Range, typename Body>
void threadedFor(const Range& range, const Body& body) {
    std::vector<Range> pieces;
    std::vector<Range> unsplit{range};
    while (!unsplit.empty()) {
        Range r = unsplit.back();
        unsplit.pop_back();
        if (r.is_divisible()) {
            Range right(r, tbb::split());  // r keeps the left half
            unsplit.push_back(right);
            unsplit.push_back(r);
        } else if (!r.empty()) {
            pieces.push_back(r);
        }
    }
    const int arena = arenaThreads();
    const int threads = std::max(
        1, std::min(arena > 0 ? arena : tbb::info::default_concurrency(), int(pieces.size())));
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;  ///< guarded by errorMutex until the join
    std::mutex errorMutex;
    auto fail = [&](std::exception_ptr e) {
        std::lock_guard lock(errorMutex);
        if (!error)
            error = std::move(e);
        failed.store(true, std::memory_order_relaxed);
    };
    auto work = [&] {
        arenaThreads() = arena;  // a loop nested in a body keeps the arena's thread count
        while (!failed.load(std::memory_order_relaxed)) {
            const std::size_t k = next.fetch_add(1, std::memory_order_relaxed);
            if (k >= pieces.size())
                break;
            try {
                body(pieces[k]);
            } catch (...) {
                fail(std::current_exception());
            }
        }
    };
    std::vector<std::thread> helpers;
    try {
        for (int t = 1; t < threads; ++t) helpers.emplace_back(work);
    } catch (...) {
        fail(std::current_exception());  // no thread: the started ones finish, then it throws
    }
    work();
    for (std::thread& t : helpers) t.join();
    if (error)
        std::rethrow_exception(error);
}

/// Sets this thread's arenaThreads() for a scope.
class ArenaThreadsScope {
public:
    explicit ArenaThreadsScope(int threads) : outer_(arenaThreads()) { arenaThreads() = threads; }
    ~ArenaThreadsScope() { arenaThreads() = outer_; }
    ArenaThreadsScope(const ArenaThreadsScope&) = delete;
    ArenaThreadsScope& operator=(const ArenaThreadsScope&) = delete;

private:
    int outer_;
};

}  // namespace detail
#endif

/// tbb::parallel_for over a range: body(const Range&) for pieces of `range`.
template <typename Range, typename Body>
void parallelFor(const Range& range, const Body& body) {
#if defined(IRT_TSAN_THREADS)
    detail::threadedFor(range, body);
#else
    tbb::parallel_for(range, body);
#endif
}

/// tbb::parallel_for over [first, last): body(i) for every index.
template <typename Index, typename Body>
void parallelFor(Index first, Index last, const Body& body) {
#if defined(IRT_TSAN_THREADS)
    if (!(first < last))
        return;  // as tbb::parallel_for does
    detail::threadedFor(tbb::blocked_range<Index>(first, last),
                        [&body](const tbb::blocked_range<Index>& r) {
                            for (Index i = r.begin(); i != r.end(); ++i) body(i);
                        });
#else
    tbb::parallel_for(first, last, body);
#endif
}

/// arena.execute(f): f's loops run on at most the arena's thread count.
template <typename F>
void arenaExecute(tbb::task_arena& arena, F&& f) {
#if defined(IRT_TSAN_THREADS)
    const detail::ArenaThreadsScope scope(arena.max_concurrency());
    std::forward<F>(f)();
#else
    arena.execute(std::forward<F>(f));
#endif
}

}  // namespace irt
