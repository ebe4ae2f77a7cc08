// SPDX-License-Identifier: MIT
//
// A cheap clock for timing many short intervals, such as one pixel each. The interpolant
// renderer splits each tile's time by pixel path (SPEC 9), one clock read per pixel. On the
// project's machines std::chrono::steady_clock::now() costs 30 ns (through the vDSO) and the
// CPU's time-stamp counter (x86: rdtsc) 12 ns, each timed over 2·10⁷ reads; perf put 4.5% of
// a walkthrough frame in the clock. The counter's rate is not assumed: TickTimer converts
// the ticks read over an interval to seconds by timing that same interval with
// steady_clock, so only a constant rate over the interval is needed (an invariant TSC: these
// CPUs report constant_tsc and nonstop_tsc). Elsewhere the ticks are steady_clock's own.
#pragma once

#include <chrono>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace irt {

/// The tick counter: monotonic at a constant rate on one machine, in no given unit.
inline std::uint64_t readTicks() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    return __rdtsc();
#else
    return std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

/// Seconds per tick over the interval since construction, measured against steady_clock.
class TickTimer {
public:
    TickTimer() noexcept : start_(std::chrono::steady_clock::now()), ticks_(readTicks()) {}

    /// 0 when no tick has passed (the interval was too short to measure).
    double secondsPerTick() const noexcept {
        const std::uint64_t ticks = readTicks();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        return ticks > ticks_ ? seconds / double(ticks - ticks_) : 0.0;
    }

private:
    std::chrono::steady_clock::time_point start_;
    std::uint64_t ticks_;
};

}  // namespace irt
