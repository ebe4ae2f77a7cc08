// SPDX-License-Identifier: MIT
#include "studio/termination.h"

#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <QCoreApplication>
#include <QSocketNotifier>

#include "studio/main_window.h"

namespace irt::studio {
namespace {

int gSockets[2] = {-1, -1};  ///< [0] read by the notifier, [1] written by the handler

extern "C" void onTerminationSignal(int signal) {
    const unsigned char number = static_cast<unsigned char>(signal);
    [[maybe_unused]] const ssize_t n = ::write(gSockets[1], &number, 1);  // async-signal-safe
}

constexpr int kSignals[] = {SIGTERM, SIGHUP};

}  // namespace

TerminationWatcher::TerminationWatcher(MainWindow& window) : window_(window) {
    if (gSockets[0] >= 0 || ::socketpair(AF_UNIX, SOCK_STREAM, 0, gSockets) != 0)
        return;  // another watcher, or no sockets: the signals keep their default action
    notifier_ = new QSocketNotifier(gSockets[0], QSocketNotifier::Read, this);
    connect(notifier_, &QSocketNotifier::activated, this, &TerminationWatcher::onSignal);
    struct sigaction action = {};
    action.sa_handler = onTerminationSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    for (int s : kSignals) ::sigaction(s, &action, nullptr);
}

TerminationWatcher::~TerminationWatcher() {
    if (!notifier_)
        return;
    for (int s : kSignals) ::signal(s, SIG_DFL);
    ::close(gSockets[0]);
    ::close(gSockets[1]);
    gSockets[0] = gSockets[1] = -1;
}

void TerminationWatcher::onSignal() {
    unsigned char number = 0;
    if (::read(gSockets[0], &number, 1) != 1)
        return;
    window_.terminate();
    QCoreApplication::exit(128 + number);
}

}  // namespace irt::studio
