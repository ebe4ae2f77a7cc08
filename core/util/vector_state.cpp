// SPDX-License-Identifier: MIT
#include "util/vector_state.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define IRT_X86_AVX_STATE 1
#endif

namespace irt {

#if defined(IRT_X86_AVX_STATE)
namespace {

// Compiled for AVX on its own (the rest of irt is not): called only where the CPU has it.
__attribute__((target("avx"))) void zeroUpper() noexcept {
    _mm256_zeroupper();
}

bool hasAvx() noexcept {
    static const bool avx = __builtin_cpu_supports("avx");
    return avx;
}

}  // namespace

void clearUpperVectorState() noexcept {
    if (hasAvx())
        zeroUpper();
}
#else
void clearUpperVectorState() noexcept {}
#endif

}  // namespace irt
