// SPDX-License-Identifier: MIT
//
// The end of a session (SIGTERM from a logout or shutdown, SIGHUP from a closed terminal)
// must not lose unsaved work: the main window writes its recovery file at once and closes
// without asking, so that the next start offers the work back.
#pragma once

#include <vector>

#include <QObject>

class QSocketNotifier;

namespace irt::studio {

class MainWindow;

/// Catches SIGTERM and SIGHUP while it lives (not one the process started with ignored, as
/// under nohup) and hands them to `window.terminate()` on the GUI thread, then ends every
/// event loop with status() as the exit code. Qt's recipe for Unix signals: the handler
/// only writes the signal's number to a socket pair, and a QSocketNotifier reads it in the
/// event loop. A signal may come while a dialog runs its own loop, or before the main one
/// starts: main() checks status() before app.exec(). The destructor restores the default
/// actions. One at a time.
class TerminationWatcher : public QObject {
    Q_OBJECT
public:
    explicit TerminationWatcher(MainWindow& window);
    ~TerminationWatcher() override;
    TerminationWatcher(const TerminationWatcher&) = delete;
    TerminationWatcher& operator=(const TerminationWatcher&) = delete;

    /// 128 + the signal caught (143 for SIGTERM), or 0 while none has come.
    int status() const { return status_; }

private:
    void onSignal();

    MainWindow& window_;
    QSocketNotifier* notifier_ = nullptr;
    std::vector<int> caught_;  ///< the signals this watcher handles
    int status_ = 0;
};

}  // namespace irt::studio
