// SPDX-License-Identifier: MIT
#include "viewport/render_controller.h"

#include <algorithm>
#include <exception>

#include "util/error.h"

namespace irt::ui {

RenderState::RenderState(std::shared_ptr<const SceneDescription> desc, std::uint64_t generation)
    : desc_(std::move(desc)), generation_(generation), scene_(std::make_shared<Scene>(*desc_)) {}

std::shared_ptr<InterpRenderer> RenderState::renderer(double epsilon, std::size_t memoryLimit) {
    std::lock_guard lock(mutex_);
    auto& r = renderers_[epsilon];
    if (r && r->options().memoryLimitBytes != memoryLimit)
        r.reset();  // frames still holding it keep it alive
    if (!r) {
        InterpOptions options;
        options.epsilon = epsilon;
        options.memoryLimitBytes = memoryLimit;
        // The renderer refers to the scene: it holds a reference to the Scene this state
        // keeps alive, and every holder of the renderer also holds the state.
        r = std::make_shared<InterpRenderer>(*scene_, options);
        std::string why;
        if (rasterizers_)
            if (auto ids = rasterizers_(&why))
                r->setIdRasterizer(std::move(ids));
    }
    return r;
}

void RenderState::retain(const std::vector<double>& keep) {
    std::lock_guard lock(mutex_);
    std::erase_if(renderers_, [&](const auto& kv) {
        return std::find(keep.begin(), keep.end(), kv.first) == keep.end();
    });
}

/// Forwards tile progress as a queued signal, at most every 2%.
class RenderController::Observer : public RenderObserver {
public:
    explicit Observer(RenderController* c) : c_(c) {}
    void onProgress(double fraction) override {
        if (fraction - last_ < 0.02 && fraction < 1.0)
            return;
        last_ = fraction;
        Q_EMIT c_->progress(fraction);
    }

private:
    RenderController* c_;
    double last_ = 0.0;
};

RenderController::RenderController(QObject* parent) : QObject(parent) {
    qRegisterMetaType<std::shared_ptr<const ViewportFrame>>();
    qRegisterMetaType<std::shared_ptr<const Image>>();
    worker_ = std::thread([this] { run(); });
}

RenderController::~RenderController() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
        if (cancel_)
            cancel_->cancel();
    }
    wake_.notify_all();
    worker_.join();
}

std::vector<double> RenderController::epsilonSteps(double epsilon) {
    return {4.0 * epsilon, 2.0 * epsilon, epsilon};
}

void RenderController::submitLocked() {
    ++pending_.id;
    dirty_ = true;
    if (cancel_)
        cancel_->cancel();
    wake_.notify_all();
}

std::uint64_t RenderController::setScene(std::shared_ptr<const SceneDescription> scene,
                                         bool cameraOnly) {
    std::lock_guard lock(mutex_);
    pending_.scene = std::move(scene);
    pending_.rebuild = pending_.rebuild || !cameraOnly;
    submitLocked();
    return pending_.id;
}

std::uint64_t RenderController::setView(const CameraDesc& camera, int width, int height) {
    std::lock_guard lock(mutex_);
    pending_.camera = camera;
    pending_.width = std::max(1, width);
    pending_.height = std::max(1, height);
    submitLocked();
    return pending_.id;
}

std::uint64_t RenderController::setSettings(const ViewportSettings& settings) {
    std::lock_guard lock(mutex_);
    pending_.settings = settings;
    submitLocked();
    return pending_.id;
}

void RenderController::setWantBase(bool want) {
    std::lock_guard lock(mutex_);
    if (pending_.wantBase == want)
        return;
    pending_.wantBase = want;
    if (want)
        submitLocked();  // the frame on screen has no base yet
}

std::uint64_t RenderController::cancelledFrames() const {
    std::lock_guard lock(mutex_);
    return cancelled_;
}

bool RenderController::superseded(std::uint64_t request) const {
    std::lock_guard lock(mutex_);
    return quit_ || (dirty_ && pending_.id != request);
}

namespace {

/// The renderers' handle on the worker's rasterizer: it never owns the GL context, so a
/// renderer may be destroyed on any thread (frames keep them alive on the GUI thread).
class SharedRasterizer final : public IdRasterizer {
public:
    explicit SharedRasterizer(const std::shared_ptr<IdRasterizer>& r)
        : real_(r), description_(r->description()) {}
    std::vector<std::uint32_t> rasterize(int width, int height,
                                         std::span<const IdPolygon> polygons) override {
        const auto r = real_.lock();
        if (!r)
            throw Error("the viewport's OpenGL context is gone");
        return r->rasterize(width, height, polygons);
    }
    std::string description() const override { return description_; }

private:
    std::weak_ptr<IdRasterizer> real_;
    std::string description_;
};

}  // namespace

void RenderController::setRasterizerFactory(RenderState::RasterizerFactory f) {
    std::lock_guard lock(mutex_);
    makeRasterizer_ = std::move(f);
}

std::unique_ptr<IdRasterizer> RenderController::fastPathRasterizer(std::string* why) {
    if (!triedRasterizer_) {
        triedRasterizer_ = true;
        RenderState::RasterizerFactory make;
        {
            std::lock_guard lock(mutex_);
            make = makeRasterizer_;
        }
        std::string reason = "no OpenGL id rasterizer was set up";
        if (make)
            rasterizer_ = make(&reason);
        Q_EMIT message(rasterizer_ ? QString("Viewport: fast path (reprojection) on %1")
                                         .arg(QString::fromStdString(rasterizer_->description()))
                                   : QString("Viewport: WARNING: no fast path, no OpenGL: %1")
                                         .arg(QString::fromStdString(reason)));
    }
    if (!rasterizer_) {
        *why = "no OpenGL";
        return nullptr;
    }
    return std::make_unique<SharedRasterizer>(rasterizer_);
}

void RenderController::run() {
    loop();
    state_.reset();
    rasterizer_.reset();  // on the thread that made its context
}

void RenderController::loop() {
    for (;;) {
        Request r;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return quit_ || dirty_; });
            if (quit_)
                return;
            r = pending_;
            pending_.rebuild = false;
            dirty_ = false;
            cancel_ = std::make_shared<CancelToken>();
        }
        if (!r.scene)
            continue;
        const bool fresh = !state_;
        if (r.rebuild || !state_) {
            // Never render the old scene after an edit: drop it before building the new one.
            state_.reset();
            try {
                state_ = std::make_shared<RenderState>(r.scene, ++generation_);
                state_->setRasterizerFactory(
                    [this](std::string* why) { return fastPathRasterizer(why); });
            } catch (const std::exception& e) {
                Q_EMIT message(QString("Viewport: cannot build the scene: %1").arg(e.what()));
                continue;
            }
        }
        renderRequest(r, r.rebuild || fresh);
    }
}

bool RenderController::renderRequest(const Request& r, bool rebuilt) {
    std::shared_ptr<CancelToken> cancel;
    {
        std::lock_guard lock(mutex_);
        cancel = cancel_;
    }
    RenderOptions options;
    options.threads = r.settings.threads;
    Observer observer(this);

    auto handOut = [&](std::shared_ptr<ViewportFrame> f) {
        if (f->frame.frame.cancelled || superseded(r.id)) {
            std::lock_guard lock(mutex_);
            ++cancelled_;
            return false;
        }
        {
            std::lock_guard lock(mutex_);
            f->id = nextFrame_++;
        }
        f->request = r.id;
        f->generation = state_->generation();
        f->camera = r.camera;
        f->state = state_;
        Q_EMIT frameReady(f);
        return true;
    };

    // 1. The preview.
    {
        const Camera small(r.camera, std::max(1, r.width / 4), std::max(1, r.height / 4));
        auto f = std::make_shared<ViewportFrame>();
        f->mode = RenderMode::Base;
        f->preview = true;
        f->frame.frame = renderBase(state_->scene(), small, options, nullptr, cancel.get());
        if (!handOut(f))
            return false;
    }
    const Camera camera(r.camera, r.width, r.height);
    // Base mode; and after an edit, whose renderers start without interpolants, a full-size
    // base frame first: it is exact and, with no interpolant to reuse, quicker than the
    // first interp frame (bench/studio_latency.cpp).
    if (r.settings.mode == RenderMode::Base || rebuilt) {
        auto f = std::make_shared<ViewportFrame>();
        f->mode = RenderMode::Base;
        f->refined = r.settings.mode == RenderMode::Base;
        f->frame.frame = renderBase(state_->scene(), camera, options, &observer, cancel.get());
        if (!handOut(f))
            return false;
        if (f->refined)
            return true;
    }

    // 2. Progressive refinement down to the user's ε.
    const std::vector<double> steps = epsilonSteps(r.settings.epsilon);
    state_->retain(steps);
    std::uint64_t lastId = 0;
    for (size_t k = 0; k < steps.size(); ++k) {
        auto f = std::make_shared<ViewportFrame>();
        f->mode = RenderMode::Interp;
        f->epsilon = steps[k];
        f->refined = k + 1 == steps.size();
        // The cap is shared by the renderers of the ε steps.
        std::shared_ptr<InterpRenderer> renderer =
            state_->renderer(steps[k], r.settings.memoryLimitBytes / steps.size());
        {
            std::lock_guard rendering(state_->renderMutex());
            f->frame = renderer->render(camera, options, &observer, cancel.get());
        }
        f->totals = renderer->totals();
        f->renderer = renderer;
        if (!handOut(f))
            return false;
        lastId = f->id;
    }
    if (r.wantBase) {
        FrameResult base = renderBase(state_->scene(), camera, options, nullptr, cancel.get());
        if (base.cancelled || superseded(r.id))
            return false;
        Q_EMIT baseReady(lastId, std::make_shared<const Image>(std::move(base.image)));
    }
    return true;
}

}  // namespace irt::ui
