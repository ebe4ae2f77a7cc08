// SPDX-License-Identifier: MIT
//
// The end of a session (SIGTERM from a logout or shutdown, SIGHUP from a closed terminal)
// must not lose unsaved work: the main window writes its recovery file at once and closes
// without asking, so that the next start offers the work back.
#pragma once

#include <QObject>

class QSocketNotifier;

namespace irt::studio {

class MainWindow;

/// Catches SIGTERM and SIGHUP while it lives and hands them to `window.terminate()` on the
/// GUI thread, then ends the event loop with status 128 + the signal. Qt's recipe for Unix
/// signals: the handler only writes the signal's number to a socket pair, and a
/// QSocketNotifier reads it in the event loop. The destructor restores the default actions.
/// One at a time.
class TerminationWatcher : public QObject {
    Q_OBJECT
public:
    explicit TerminationWatcher(MainWindow& window);
    ~TerminationWatcher() override;
    TerminationWatcher(const TerminationWatcher&) = delete;
    TerminationWatcher& operator=(const TerminationWatcher&) = delete;

private:
    void onSignal();

    MainWindow& window_;
    QSocketNotifier* notifier_ = nullptr;
};

}  // namespace irt::studio
