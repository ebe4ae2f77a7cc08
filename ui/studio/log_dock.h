// SPDX-License-Identifier: MIT
//
// LogDock: the Log panel, a read-only list of time-stamped messages (loads, saves, refused
// edits, render errors). Errors are also shown in a message box by the main window.
#pragma once

#include <QPlainTextEdit>

namespace irt::studio {

class LogDock : public QPlainTextEdit {
    Q_OBJECT
public:
    explicit LogDock(QWidget* parent = nullptr);

public Q_SLOTS:
    void info(const QString& text);
    void error(const QString& text);
};

}  // namespace irt::studio
