// SPDX-License-Identifier: MIT
//
// PreviewRenderer: renders the scene with the base ray tracer at a small size on a worker
// thread, for the central area until the interactive viewport takes over. Each request
// cancels the frame in progress (CancelToken) and replaces any waiting one, so the UI
// never blocks and never shows a frame older than the last edit it asked for.
#pragma once

#include <QImage>
#include <QObject>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "image/image.h"
#include "render/renderer.h"
#include "scene/description.h"

namespace irt::studio {

class PreviewRenderer : public QObject {
    Q_OBJECT
public:
    explicit PreviewRenderer(QObject* parent = nullptr);
    ~PreviewRenderer() override;

    /// Renders `scene` from its camera, `width` pixels wide (height from the scene's aspect).
    void request(std::shared_ptr<const SceneDescription> scene, int width, int threads);
    /// Stops rendering (the frame in progress is cancelled).
    void stop();

Q_SIGNALS:
    /// A finished frame: the display image, the linear image, and its wall time.
    void frameReady(const QImage& image, std::shared_ptr<const irt::Image> linear, double ms);
    void failed(const QString& message);

private:
    struct Job {
        std::shared_ptr<const SceneDescription> scene;
        int width = 0, threads = 0;
    };
    void run();

    std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Job> pending_;
    std::shared_ptr<CancelToken> cancel_;
    bool quit_ = false;
    std::thread worker_;
};

/// The display (sRGB, 8-bit) image of a linear one.
QImage toQImage(const Image& image);

}  // namespace irt::studio
