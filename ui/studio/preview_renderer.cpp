// SPDX-License-Identifier: MIT
#include "studio/preview_renderer.h"

#include <algorithm>
#include <exception>

#include "render/camera.h"
#include "render/scene.h"
#include "util/error.h"
#include "util/vector_state.h"

namespace irt::studio {

QImage toQImage(const Image& image) {
    QImage out(image.width(), image.height(), QImage::Format_RGB888);
    for (int j = 0; j < image.height(); ++j) {
        uchar* row = out.scanLine(j);
        for (int i = 0; i < image.width(); ++i) {
            const glm::vec3& c = image.at(i, j);
            row[3 * i + 0] = encodeSrgb8(c.x);
            row[3 * i + 1] = encodeSrgb8(c.y);
            row[3 * i + 2] = encodeSrgb8(c.z);
        }
    }
    return out;
}

PreviewRenderer::PreviewRenderer(QObject* parent) : QObject(parent) {
    worker_ = std::thread([this] { run(); });
}

PreviewRenderer::~PreviewRenderer() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
        pending_.reset();
        if (cancel_)
            cancel_->cancel();
    }
    wake_.notify_all();
    worker_.join();
}

void PreviewRenderer::request(std::shared_ptr<const SceneDescription> scene, int width,
                              int threads) {
    {
        std::lock_guard lock(mutex_);
        pending_ = Job{std::move(scene), width, threads};
        if (cancel_)
            cancel_->cancel();
    }
    wake_.notify_all();
}

void PreviewRenderer::stop() {
    std::lock_guard lock(mutex_);
    pending_.reset();
    if (cancel_)
        cancel_->cancel();
}

void PreviewRenderer::run() {
    for (;;) {
        Job job;
        std::shared_ptr<CancelToken> cancel;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [this] { return quit_ || pending_.has_value(); });
            if (quit_)
                return;
            job = std::move(*pending_);
            pending_.reset();
            cancel_ = std::make_shared<CancelToken>();
            cancel = cancel_;
        }
        clearUpperVectorState();  // as RenderController's worker does, for each request
        try {
            const SettingsDesc& s = job.scene->settings;
            int width = std::max(8, job.width);
            int height = std::max(8, int(double(width) * s.height / std::max(1, s.width)));
            Scene scene(*job.scene);
            RenderOptions options;
            options.threads = job.threads;
            FrameResult frame = renderBase(scene, Camera(job.scene->camera, width, height), options,
                                           nullptr, cancel.get());
            if (frame.cancelled || cancel->cancelled())
                continue;
            auto linear = std::make_shared<const Image>(std::move(frame.image));
            QImage shown = toQImage(*linear);
            double ms = frame.wallMs;
            QMetaObject::invokeMethod(
                this, [this, shown, linear, ms] { Q_EMIT frameReady(shown, linear, ms); },
                Qt::QueuedConnection);
        } catch (const std::exception& e) {  // a scene that does not build; out of memory
            QString message = QString::fromStdString(e.what());
            QMetaObject::invokeMethod(
                this, [this, message] { Q_EMIT failed(message); }, Qt::QueuedConnection);
        }
    }
}

}  // namespace irt::studio
