// SPDX-License-Identifier: MIT
//
// A full disk, simulated: with RLIMIT_FSIZE lowered, write() fails part-way with EFBIG,
// even for root, after the file was created.
#pragma once

#include <sys/resource.h>

#include <csignal>

#include <gtest/gtest.h>

namespace irt::testing {

/// Runs `write` with files limited to `bytes` and SIGXFSZ ignored (so that the failing
/// write returns EFBIG instead of killing the process), then restores both.
template <typename F>
void withFileSizeLimit(rlim_t bytes, F&& write) {
    struct rlimit saved {};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit tight = saved;
    tight.rlim_cur = bytes;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &tight), 0);
    write();
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, oldHandler);
}

}  // namespace irt::testing
