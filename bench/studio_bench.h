// SPDX-License-Identifier: MIT
//
// What the studio benchmarks share: a viewport shown with its main pane (the render size)
// at width × height, its log going to stderr.
#pragma once

#include <cstdio>

#include "viewport/viewport.h"

#include <QApplication>

namespace irt::bench {

inline void showViewport(QApplication& app, ui::Viewport& viewport,
                         const ui::ViewportSettings& settings, int width, int height) {
    viewport.setSettings(settings);
    viewport.show();
    viewport.resize(width, height);
    app.processEvents();
    const QSize pane = viewport.renderSize();
    viewport.resize(width + (width - pane.width()), height + (height - pane.height()));
    app.processEvents();
    // The viewport's log (whether the fast path has OpenGL, refused edits) to stderr.
    QObject::connect(&viewport, &ui::Viewport::message,
                     [](const QString& m) { std::fprintf(stderr, "%s\n", qPrintable(m)); });
}

}  // namespace irt::bench
