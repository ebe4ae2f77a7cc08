// SPDX-License-Identifier: MIT
//
// What the studio's viewport tests share: one studio window with the viewport on a scene,
// waiting for its refined frame, checking a frame against a fresh base render, and closing
// the error boxes a test expects.
#pragma once

#include <QElapsedTimer>
#include <QMessageBox>
#include <QSignalSpy>
#include <QTest>
#include <functional>
#include <memory>
#include <vector>

#include "interp/verify.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "studio/attach_viewport.h"
#include "studio/main_window.h"
#include "viewport/viewport.h"

namespace irt::studio::testing {

inline const QString kScenes = QStringLiteral(IRT_SOURCE_DIR "/scenes/");
using FramePtr = std::shared_ptr<const ui::ViewportFrame>;

/// The statistics of the frames since `from`, up to the first refined one that `accept`
/// takes (false when none came in time).
inline bool waitRefined(QSignalSpy& spy, int from,
                        const std::function<bool(const ui::ViewportStats&)>& accept,
                        std::vector<ui::ViewportStats>* seen, int timeoutMs = 120000) {
    QElapsedTimer t;
    t.start();
    int next = from;
    while (t.elapsed() < timeoutMs) {
        for (; next < spy.count(); ++next) {
            const auto s = spy.at(next).at(0).value<ui::ViewportStats>();
            seen->push_back(s);
            if (s.refined && accept(s))
                return true;
        }
        spy.wait(50);
    }
    return false;
}

/// Zero ε violations of `f` against a fresh base render of `desc` at its camera and size.
inline VerifyResult againstFreshBase(const ui::ViewportFrame& f, const SceneDescription& desc) {
    const Image& image = f.frame.frame.image;
    const Scene fresh(desc);
    const FrameResult base =
        renderBase(fresh, Camera(f.camera, image.width(), image.height()), RenderOptions{});
    return verifyFrame(image, base.image, f.epsilon);
}

/// Closes and deletes every error box of `window` (MainWindow::showError); returns how many
/// there were.
inline int closeErrorBoxes(QWidget& window) {
    const QList<QMessageBox*> boxes = window.findChildren<QMessageBox*>("errorBox");
    for (QMessageBox* box : boxes) {
        box->setAttribute(Qt::WA_DeleteOnClose, false);
        box->close();
        delete box;
    }
    return int(boxes.size());
}

/// One studio window with the viewport, showing `scene`.
struct Studio {
    MainWindow window;
    ui::Viewport* viewport = new ui::Viewport;
    std::unique_ptr<QSignalSpy> stats;

    explicit Studio(const QString& scene) {
        attachViewport(window, viewport);
        stats = std::make_unique<QSignalSpy>(viewport, &ui::Viewport::frameStats);
        window.resize(900, 650);
        window.show();
        QString error;
        if (!window.document()->open(scene, &error))
            qFatal("cannot open %s: %s", qPrintable(scene), qPrintable(error));
    }
    /// Waits for a refined interp frame of the current document state that arrived after
    /// frame statistics number `from`, then until the worker is quiet (no frame for a
    /// moment).
    bool settle(int from = 0) {
        std::vector<ui::ViewportStats> seen;
        const auto current = [this] {
            const FramePtr f = viewport->latestFullFrame();
            return f && f->refined && f->mode == ui::RenderMode::Interp &&
                   &f->state->description() == window.document()->snapshot().get();
        };
        if (!waitRefined(
                *stats, from, [&](const ui::ViewportStats&) { return current(); }, &seen))
            return false;
        for (;;) {
            const int n = int(stats->count());
            QTest::qWait(300);
            if (stats->count() == n)
                return current();
        }
    }
};

}  // namespace irt::studio::testing
