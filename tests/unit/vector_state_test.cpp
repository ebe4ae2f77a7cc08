// SPDX-License-Identifier: MIT
//
// clearUpperVectorState leaves the AVX upper state unused (XINUSE bit 2, read by
// xgetbv(1)) after 256-bit code made it dirty, as Qt's start does on the GUI thread.
#include <gtest/gtest.h>

#include "util/vector_state.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <cpuid.h>

namespace irt {
namespace {

/// Whether xgetbv(1) (the XINUSE bitmap) can be read here.
bool canReadInUse() {
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid_count(0xd, 1, &a, &b, &c, &d))
        return false;
    return (a & (1u << 2)) != 0;
}

bool upperInUse() {
    unsigned lo = 0, hi = 0;
    asm volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(1));
    return (lo & (1u << 2)) != 0;
}

/// Leaves a non-zero value in ymm0's upper half and reads the state in the same asm (a
/// function compiled for AVX would end with a vzeroupper of the compiler's).
bool dirtyUpper() {
    static const float ones[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    unsigned lo = 0, hi = 0;
    asm volatile(
        "vmovups %2, %%ymm0\n\t"
        "xgetbv"
        : "=a"(lo), "=d"(hi)
        : "m"(ones), "c"(1)
        : "xmm0");
    return (lo & (1u << 2)) != 0;
}

TEST(VectorState, ClearingLeavesTheUpperHalvesUnused) {
    if (!__builtin_cpu_supports("avx") || !canReadInUse())
        GTEST_SKIP() << "no AVX, or no xgetbv(1) to read its state";
    ASSERT_TRUE(dirtyUpper());
    ASSERT_TRUE(upperInUse());  // until something clears it
    clearUpperVectorState();
    EXPECT_FALSE(upperInUse());
}

}  // namespace
}  // namespace irt
#else
TEST(VectorState, ClearingLeavesTheUpperHalvesUnused) {
    GTEST_SKIP() << "not x86-64";
}
#endif
