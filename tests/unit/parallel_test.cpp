// SPDX-License-Identifier: MIT
//
// util/parallel.h: the loops cover their range once, propagate a body's exception, and,
// in the TSan build, leave a race in a body visible to ThreadSanitizer (the gate the
// sanitized suite relies on; docs/architecture.md, "Threads").
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/parallel.h"

namespace irt {
namespace {

TEST(Parallel, EveryIndexOnce) {
    std::vector<std::atomic<int>> seen(10000);
    parallelFor(0, int(seen.size()), [&](int i) { seen[size_t(i)].fetch_add(1); });
    for (const auto& s : seen) ASSERT_EQ(s.load(), 1);

    std::vector<std::atomic<int>> rows(1000);
    tbb::task_arena arena(2);
    arenaExecute(arena, [&] {
        parallelFor(tbb::blocked_range<size_t>(0, rows.size(), 16), [&](const auto& r) {
            EXPECT_LE(r.size(), 16u);
            for (size_t k = r.begin(); k != r.end(); ++k) rows[k].fetch_add(1);
        });
    });
    for (const auto& s : rows) ASSERT_EQ(s.load(), 1);
}

TEST(Parallel, EmptyAndReversedRangesDoNothing) {
    int calls = 0;
    parallelFor(5, 5, [&](int) { ++calls; });
    parallelFor(7, 3, [&](int) { ++calls; });
    EXPECT_EQ(calls, 0);
}

TEST(Parallel, ABodysExceptionReachesTheCaller) {
    std::atomic<int> ran{0};
    EXPECT_THROW(parallelFor(0, 1000,
                             [&](int i) {
                                 ran.fetch_add(1);
                                 if (i == 500)
                                     throw std::runtime_error("body failed");
                             }),
                 std::runtime_error);
    EXPECT_GE(ran.load(), 1);
}

#if defined(IRT_TSAN_THREADS)
/// Piece i writes v[i] and reads v[i - 500]: pieces far apart in the order they are handed
/// out, on different threads, with nothing ordering them.
void racyLoop() {
    std::vector<long> v(1000, 1);
    tbb::task_arena two(2);  // two threads on any machine
    arenaExecute(two, [&] {
        parallelFor(0, int(v.size()), [&](int i) {
            const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
            while (std::chrono::steady_clock::now() < until) {
            }
            v[size_t(i)] = 2;
            if (i >= 500)
                v[size_t(i)] += v[size_t(i) - 500];
        });
    });
    std::exit(v[999] > 0 ? 0 : 1);
}

TEST(ParallelDeathTest, ThreadSanitizerSeesARaceInALoopBody) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    // TSan exits with 66 after a report (at once with halt_on_error=1, as the suite runs).
    EXPECT_EXIT(racyLoop(), testing::ExitedWithCode(66), "ThreadSanitizer: data race");
}
#endif

}  // namespace
}  // namespace irt
