// SPDX-License-Identifier: MIT
//
// Catching a Unix signal the way both front ends want it: the handler runs with SA_RESTART,
// and a signal the process was started with ignored (nohup, a shell's background job) is
// left ignored, as the user asked.
#pragma once

#include <signal.h>

namespace irt {

/// Installs `handler` for `signal` (SA_RESTART, no signals masked) unless the signal is
/// ignored now; true if it was installed.
inline bool catchUnlessIgnored(int signal, void (*handler)(int)) {
    struct sigaction old = {};
    if (::sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN)
        return false;
    struct sigaction action = {};
    action.sa_handler = handler;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    return ::sigaction(signal, &action, nullptr) == 0;
}

}  // namespace irt
