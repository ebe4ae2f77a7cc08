// SPDX-License-Identifier: MIT
#include "studio/termination.h"

#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

#include <QCoreApplication>
#include <QSocketNotifier>

#include "studio/main_window.h"
#include "util/signals.h"

namespace irt::studio {
namespace {

int gSockets[2] = {-1, -1};  ///< [0] read by the notifier, [1] written by the handler

extern "C" void onTerminationSignal(int signal) {
    const int savedErrno = errno;  // for the code the signal interrupted
    const unsigned char number = static_cast<unsigned char>(signal);
    // async-signal-safe; the socket does not block, so a flood of signals drops bytes
    [[maybe_unused]] const ssize_t n = ::write(gSockets[1], &number, 1);
    errno = savedErrno;
}

constexpr int kSignals[] = {SIGTERM, SIGHUP};

}  // namespace

TerminationWatcher::TerminationWatcher(MainWindow& window) : window_(window) {
    if (gSockets[0] >= 0 ||
        ::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, gSockets) != 0)
        return;  // another watcher, or no sockets: the signals keep their default action
    notifier_ = new QSocketNotifier(gSockets[0], QSocketNotifier::Read, this);
    connect(notifier_, &QSocketNotifier::activated, this, &TerminationWatcher::onSignal);
    for (int s : kSignals)
        if (catchUnlessIgnored(s, onTerminationSignal))
            caught_.push_back(s);
}

TerminationWatcher::~TerminationWatcher() {
    if (!notifier_)
        return;
    for (int s : caught_) ::signal(s, SIG_DFL);
    ::close(gSockets[0]);
    ::close(gSockets[1]);
    gSockets[0] = gSockets[1] = -1;
}

void TerminationWatcher::onSignal() {
    unsigned char number = 0;
    if (::read(gSockets[0], &number, 1) != 1)
        return;
    if (status_ != 0)
        return;  // already ending
    status_ = 128 + number;
    window_.terminate();
    QCoreApplication::exit(status_);
}

}  // namespace irt::studio
