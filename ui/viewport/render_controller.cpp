// SPDX-License-Identifier: MIT
#include "viewport/render_controller.h"

#include <algorithm>
#include <exception>

#include "scene/save.h"
#include "util/error.h"
#include "util/vector_state.h"

namespace irt::ui {

/// A renderer and the Scene it refers to: whoever holds the renderer (through an aliasing
/// shared_ptr) holds the box, so the Scene lives as long as the renderer. `scene` is
/// declared first, so the renderer goes first. While an edit moves the renderer, `previous`
/// keeps the scene it came from; it stays set only when the edit failed half-way (the
/// renderer may then refer to either scene).
struct RenderState::Box {
    Box(std::shared_ptr<const Scene> s, const InterpOptions& options)
        : scene(std::move(s)), renderer(*scene, options) {}
    std::shared_ptr<const Scene> scene;
    std::shared_ptr<const Scene> previous;
    InterpRenderer renderer;
};

RenderState::RenderState(std::shared_ptr<const SceneDescription> desc, std::uint64_t generation)
    : desc_(std::move(desc)),
      json_(nlohmann::json::parse(sceneToJson(*desc_))),
      generation_(generation),
      scene_(std::make_shared<Scene>(*desc_)) {}

namespace {

bool sameOptions(const InterpOptions& o, std::size_t memoryLimit, bool reweightLights,
                 std::optional<double> minPixels) {
    return o.memoryLimitBytes == memoryLimit && o.reweightLights == reweightLights &&
           o.minPixels == minPixels.value_or(InterpOptions{}.minPixels);
}

}  // namespace

std::shared_ptr<InterpRenderer> RenderState::renderer(double epsilon, std::size_t memoryLimit,
                                                      bool reweightLights,
                                                      std::optional<double> minPixels) {
    std::lock_guard lock(mutex_);
    auto& box = renderers_[epsilon];
    if (box && !sameOptions(box->renderer.options(), memoryLimit, reweightLights, minPixels))
        box.reset();  // frames still holding it keep it (and its scene) alive
    if (!box) {
        InterpOptions options;
        options.epsilon = epsilon;
        options.memoryLimitBytes = memoryLimit;
        options.reweightLights = reweightLights;
        if (minPixels)
            options.minPixels = *minPixels;
        // Edits come with the camera still: keep each pixel and what it depends on, so the
        // frame after an edit renders only what the edit reached (interp_pixels.cpp).
        // renderRequest turns it off for the coarser ε steps.
        options.reusePixels = true;
        box = std::make_shared<Box>(scene_, options);
        std::string why;
        if (rasterizers_)
            if (auto ids = rasterizers_(&why))
                box->renderer.setIdRasterizer(std::move(ids));
    }
    return std::shared_ptr<InterpRenderer>(box, &box->renderer);
}

bool RenderState::hasRenderer(double epsilon, std::size_t memoryLimit, bool reweightLights,
                              std::optional<double> minPixels) {
    std::lock_guard lock(mutex_);
    const auto it = renderers_.find(epsilon);
    return it != renderers_.end() && it->second &&
           sameOptions(it->second->renderer.options(), memoryLimit, reweightLights, minPixels);
}

void RenderState::retire() {
    std::scoped_lock lock(renderMutex_, mutex_);
    handedOn_ = true;
    renderers_.clear();
}

std::map<double, EditStats> RenderState::adoptRenderers(RenderState& old, const SceneChange& change,
                                                        std::string* failure) {
    std::map<double, std::shared_ptr<Box>> moved;
    {
        // No frame of `old` reads a renderer from here on (ViewportFrame::lockRenderer).
        std::scoped_lock lock(old.renderMutex_, old.mutex_);
        old.handedOn_ = true;
        moved.swap(old.renderers_);
    }
    std::map<double, EditStats> stats;
    std::lock_guard rendering(renderMutex_);
    for (auto it = moved.begin(); it != moved.end();) {
        Box& box = *it->second;
        box.previous = box.scene;
        box.scene = scene_;
        try {
            stats[it->first] = box.renderer.applyEdit(*scene_, change);
            box.previous.reset();  // `old` still holds that scene: it outlived applyEdit
            ++it;
        } catch (const std::exception& e) {
            // Its interpolants are in doubt: the box (both scenes kept) goes with the frames
            // that hold it, and renderer() makes a fresh one.
            if (failure)
                *failure = e.what();
            it = moved.erase(it);
        }
    }
    std::lock_guard lock(mutex_);
    renderers_ = std::move(moved);
    return stats;
}

void RenderState::retain(const std::vector<double>& keep) {
    std::lock_guard lock(mutex_);
    std::erase_if(renderers_, [&](const auto& kv) {
        return std::find(keep.begin(), keep.end(), kv.first) == keep.end();
    });
}

const InterpRenderer* ViewportFrame::lockRenderer(std::unique_lock<std::mutex>& lock,
                                                  bool* busy) const {
    if (busy)
        *busy = false;
    if (!renderer || !state)
        return nullptr;
    lock = std::unique_lock(state->renderMutex(), std::try_to_lock);
    if (!lock.owns_lock()) {
        if (busy)
            *busy = true;
        return nullptr;
    }
    if (state->handedOn()) {
        lock.unlock();
        return nullptr;
    }
    return renderer.get();
}

/// Forwards tile progress as a queued signal, at most every 2%. One observer serves every
/// pass of a request (preview, then each ε step): a fraction below the last one starts
/// the next pass.
class RenderController::Observer : public RenderObserver {
public:
    explicit Observer(RenderController* c) : c_(c) {}
    void onProgress(double fraction) override {
        if (fraction < last_)
            last_ = 0.0;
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
    return submitScene(std::move(scene), !cameraOnly, false);
}

std::uint64_t RenderController::openScene(std::shared_ptr<const SceneDescription> scene) {
    return submitScene(std::move(scene), true, true);
}

std::uint64_t RenderController::submitScene(std::shared_ptr<const SceneDescription> scene,
                                            bool rebuild, bool fresh) {
    std::lock_guard lock(mutex_);
    pending_.scene = std::move(scene);
    if (rebuild) {
        pending_.rebuild = true;
        pending_.edited = std::chrono::steady_clock::now();
    }
    pending_.fresh = pending_.fresh || fresh;  // until the worker takes the request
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

void RenderController::setPlayback(bool on) {
    std::lock_guard lock(mutex_);
    pending_.playback = on;
}

bool RenderController::stop() {
    std::lock_guard lock(mutex_);
    const bool was = rendering_ || dirty_;
    dirty_ = false;  // pending_ keeps its rebuild flag for the next request
    if (cancel_)
        cancel_->cancel();
    return was;
}

bool RenderController::busy() const {
    std::lock_guard lock(mutex_);
    return rendering_ || dirty_;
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
    IdImage rasterize(int width, int height, std::span<const IdPolygon> polygons) override {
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
        if (make) {
            try {
                rasterizer_ = make(&reason);
            } catch (const std::exception& e) {
                // Not asked again: the frames from now on go without the fast path, and the
                // log says so; this one fails, and the viewport says why.
                Q_EMIT message(QString("Viewport: WARNING: no fast path: %1").arg(e.what()));
                throw;
            }
        }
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
            pending_.fresh = false;
            dirty_ = false;
            rendering_ = true;
            cancel_ = std::make_shared<CancelToken>();
        }
        // The thread started with the GUI thread's registers, and a GL call may leave the
        // AVX upper state in use: either would slow every SSE instruction of the request.
        clearUpperVectorState();
        // Build for an edit, or for a first scene. A scene that failed to build fails again
        // from another camera (the camera is no part of the build): only a request that asks
        // for a rebuild (an edit, or F5 after fixing a file on disk) tries it again.
        const bool build = r.rebuild || (!state_ && !buildFailed_);
        if (r.scene && (build ? rebuild(r) : state_ != nullptr)) {
            try {
                renderRequest(r);
            } catch (const std::exception& e) {
                // Out of memory (a huge Render size on a small machine), or a fault in the
                // renderer: the request is lost, not the session. What the renderers hold may
                // be half-made, so they go, and the viewport says why (as for a scene that
                // does not build) until an edit or F5 builds the scene again.
                if (state_)
                    state_->retire();
                state_.reset();
                edit_.reset();
                buildFailed_ = true;
                Q_EMIT buildFailed(r.id, QString("The render failed: %1. Edit the scene or "
                                                 "press F5 to try again.")
                                             .arg(QString::fromUtf8(e.what())));
            }
        }
        std::lock_guard lock(mutex_);
        rendering_ = false;
    }
}

namespace {

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

bool RenderController::rebuild(const Request& r) {
    auto report = std::make_shared<EditReport>();
    report->requested = r.edited;
    std::shared_ptr<RenderState> next;
    try {
        const auto t = std::chrono::steady_clock::now();
        next = std::make_shared<RenderState>(r.scene, ++generation_);
        report->buildMs = msSince(t);
        next->setRasterizerFactory([this](std::string* why) { return fastPathRasterizer(why); });
    } catch (const std::exception& e) {
        // Never render the old scene after an edit.
        state_.reset();
        edit_.reset();
        buildFailed_ = true;
        Q_EMIT buildFailed(r.id, QString::fromStdString(e.what()));
        return false;
    }
    buildFailed_ = false;
    if (!state_ || r.fresh) {
        // The first scene (or the first after one that could not be built), or another
        // document: nothing to keep.
        state_ = std::move(next);
        edit_.reset();
        firstFullFrame_ = true;
        return true;
    }
    try {
        auto t = std::chrono::steady_clock::now();
        const SceneChange change =
            diffScenes(state_->json(), state_->description(), state_->scene(), next->json(),
                       next->description(), next->scene());
        report->diffMs = msSince(t);
        report->kind = change.kind();
        t = std::chrono::steady_clock::now();
        std::string failure;
        const std::map<double, EditStats> stats = next->adoptRenderers(*state_, change, &failure);
        report->applyMs = msSince(t);
        report->renderers = int(stats.size());
        if (!failure.empty())
            Q_EMIT message(
                QString("Viewport: an edit could not keep a renderer's interpolants (%1); it "
                        "starts afresh")
                    .arg(QString::fromStdString(failure)));
        const double eps = r.settings.epsilon;
        const auto mine = stats.find(eps);
        if (mine != stats.end()) {
            report->stats = mine->second;
            const EditStats& e = mine->second;
            const std::size_t cap = r.settings.memoryLimitBytes / epsilonSteps(eps).size();
            // Most interpolants, or most of the last frame's pixels, survived: the user's ε
            // straight away (see the header).
            const std::uint64_t pixels = std::uint64_t(r.width) * std::uint64_t(r.height);
            report->direct =
                r.settings.mode == RenderMode::Interp &&
                ((!e.reset && e.alive > 0 && 2 * e.invalidated < e.alive) ||
                 2 * e.pixelsKept > pixels) &&
                next->hasRenderer(eps, cap, r.settings.reweightLights, r.settings.minPixels);
        }
    } catch (const std::exception& e) {
        // diffScenes failed: the old renderers stay with the old state; new ones are made.
        report->stats.reset();
        report->direct = false;
        Q_EMIT message(QString("Viewport: cannot compare the edited scene: %1").arg(e.what()));
    }
    state_ = std::move(next);  // the old state goes once no frame holds it
    edit_ = std::move(report);
    firstFullFrame_ = true;
    return true;
}

bool RenderController::renderRequest(const Request& r) {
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
        f->edit = edit_;
        if (!f->preview)
            firstFullFrame_ = false;
        Q_EMIT frameReady(f);
        if (f->refined)
            edit_.reset();  // shown: the frames after this one answer later requests
        return true;
    };

    // 1. The preview (not in playback: each frame of a path is a request of its own, and
    // its frame at ε is what is played).
    if (!r.playback) {
        const Camera small(r.camera, std::max(1, r.width / 4), std::max(1, r.height / 4));
        auto f = std::make_shared<ViewportFrame>();
        f->mode = RenderMode::Base;
        f->preview = true;
        f->frame.frame = renderBase(state_->scene(), small, options, nullptr, cancel.get());
        if (!handOut(f))
            return false;
    }
    const Camera camera(r.camera, r.width, r.height);
    const std::vector<double> all = epsilonSteps(r.settings.epsilon);
    // The cap is shared by the renderers of the ε steps.
    const std::size_t cap = r.settings.memoryLimitBytes / all.size();
    // The first full frame after an edit that kept most interpolants: the user's ε at once
    // (see the header). `rebuilt`: no full frame of this state has been shown yet (the
    // request that brought the edit may have been cancelled by a camera move).
    const bool rebuilt = firstFullFrame_;
    const bool direct =
        r.playback ||
        (rebuilt && edit_ && edit_->direct && r.settings.mode == RenderMode::Interp &&
         state_->hasRenderer(all.back(), cap, r.settings.reweightLights, r.settings.minPixels));
    // Base mode; and for a new scene, or after an edit that left little to reuse, a
    // full-size base frame first: it is exact and, with few interpolants to reuse, quicker
    // than the first interp frame (bench/studio_latency.cpp).
    if (r.settings.mode == RenderMode::Base || (rebuilt && !direct)) {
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
    const std::vector<double> steps = direct ? std::vector<double>{all.back()} : all;
    state_->retain(all);
    std::uint64_t lastId = 0;
    for (size_t k = 0; k < steps.size(); ++k) {
        auto f = std::make_shared<ViewportFrame>();
        f->mode = RenderMode::Interp;
        f->epsilon = steps[k];
        f->refined = k + 1 == steps.size();
        std::shared_ptr<InterpRenderer> renderer =
            state_->renderer(steps[k], cap, r.settings.reweightLights, r.settings.minPixels);
        {
            std::lock_guard rendering(state_->renderMutex());
            // Only the user's ε renders the frames after an edit (`direct`), so only its
            // renderer keeps a pixel cache: the coarser steps' would cost every edit a pass
            // over their pixels, and each 100 bytes a pixel and more, for frames they never draw.
            // Nor does a playback's: its camera moves every frame, so no pixel could be kept.
            renderer->setReusePixels(steps[k] == all.back() && !r.playback);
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
