// SPDX-License-Identifier: MIT
#include "studio/log_dock.h"

#include <QTime>

namespace irt::studio {

LogDock::LogDock(QWidget* parent) : QPlainTextEdit(parent) {
    setReadOnly(true);
    setMaximumBlockCount(5000);
}

void LogDock::info(const QString& text) {
    appendPlainText(QTime::currentTime().toString("HH:mm:ss ") + text);
}

void LogDock::error(const QString& text) {
    appendPlainText(QTime::currentTime().toString("HH:mm:ss ") + tr("error: ") + text);
}

}  // namespace irt::studio
