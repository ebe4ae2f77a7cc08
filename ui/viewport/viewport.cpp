// SPDX-License-Identifier: MIT
#include "viewport/viewport.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <QAction>
#include <QActionGroup>
#include <QHBoxLayout>
#include <QOffscreenSurface>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>

#include "gl/id_buffer.h"
#include "viewport/navigation.h"
#include "viewport/qt_gl_context.h"
#include "viewport/render_controller.h"
#include "viewport/view_pane.h"

namespace irt::ui {
namespace {

struct DebugViewInfo {
    DebugView view;
    const char* label;
    const char* key;
    const char* tip;
};

const DebugViewInfo kDebugViews[] = {
    {DebugView::None, "Image", "0", "The rendered image"},
    {DebugView::Paths, "Paths", "1",
     "Error-coded paths: blue-gray interpolated, green shadows, yellow silhouettes, pink "
     "nonlinear, orange TIR, dark gray cost model, red not bounded, cyan eye inside"},
    {DebugView::Error, "Error", "2",
     "|interp − base| / (ε·max(base, τ)); white is the bound (renders base on demand)"},
    {DebugView::Bound, "Bound", "3", "The interpolant's error bound over ε·max(L, τ)"},
    {DebugView::Reprojection, "Reprojection", "4",
     "The reprojection buffer: one false colour per cell reprojected from the last frame"},
    {DebugView::Spans, "Spans", "5",
     "Fast-path pixels in purple, each scanline span's first pixel green and last red"},
    {DebugView::Linetree, "Linetree", "6",
     "The selected object's linetree cells: front faces blue, back faces pink (Figs. 13–14)"},
};

}  // namespace

bool Viewport::debugViewAvailable(DebugView, QString* why) {
    if (why)
        why->clear();
    return true;
}

Viewport::Viewport(QWidget* parent) : QWidget(parent) {
    qRegisterMetaType<irt::CameraDesc>();
    qRegisterMetaType<ViewportStats>();
    qRegisterMetaType<PixelReport>();
    setFocusPolicy(Qt::StrongFocus);
    clock_.start();

    controller_ = new RenderController(this);
    connect(controller_, &RenderController::frameReady, this, &Viewport::onFrame,
            Qt::QueuedConnection);
    connect(controller_, &RenderController::baseReady, this, &Viewport::onBase,
            Qt::QueuedConnection);
    connect(
        controller_, &RenderController::progress, this,
        [this](double f) {
            if (!stopped_)
                Q_EMIT renderProgress(f);
        },
        Qt::QueuedConnection);
    connect(controller_, &RenderController::message, this, &Viewport::message,
            Qt::QueuedConnection);
    connect(
        controller_, &RenderController::buildFailed, this,
        [this](quint64 request, const QString& text) {
            if (request < sceneRequest_)
                return;  // a later scene is on its way
            buildError_ = text;
            endPlayback(true, "ended: the scene cannot render");
            latest_.reset();  // never show the old scene for the new one
            latestFull_.reset();
            stopAction_->setEnabled(false);
            updatePanes();
            Q_EMIT renderStopped();
            Q_EMIT buildFailed(text);
        },
        Qt::QueuedConnection);
    // The fast path's id buffer (SPEC 5) is drawn in a Qt OpenGL context of the viewport,
    // made on the render thread on this offscreen surface (created here: Qt wants surfaces
    // made on the GUI thread). Where Qt has no OpenGL (the offscreen platform of the
    // tests), irt's own headless EGL or OSMesa context serves; with neither there is no
    // fast path, and the log says so once.
    auto* surface = new QOffscreenSurface(nullptr, this);
    surface->create();
    controller_->setRasterizerFactory([surface](std::string* why) -> std::unique_ptr<IdRasterizer> {
        std::string qtWhy, headlessWhy;
        if (auto r = createQtIdRasterizer(surface, &qtWhy))
            return r;
        if (auto r = createHeadlessIdRasterizer(&headlessWhy))
            return r;
        *why = qtWhy + "; " + headlessWhy;
        return nullptr;
    });

    toolbar_ = new QToolBar(this);
    toolbar_->setIconSize({16, 16});
    debugActions_ = new QActionGroup(this);
    for (const DebugViewInfo& d : kDebugViews) {
        QAction* a = toolbar_->addAction(d.label);
        a->setCheckable(true);
        a->setData(int(d.view));
        a->setShortcut(QKeySequence(d.key));
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        QString why;
        if (debugViewAvailable(d.view, &why)) {
            a->setToolTip(QString("%1 (%2)").arg(d.tip, d.key));
        } else {
            a->setEnabled(false);
            a->setToolTip(why);
        }
        a->setChecked(d.view == DebugView::None);
        debugActions_->addAction(a);
        addAction(a);
        connect(a, &QAction::triggered, this, [this, v = d.view] { setDebugView(v); });
    }
    toolbar_->addSeparator();
    sideAction_ = toolbar_->addAction("Side by side");
    sideAction_->setCheckable(true);
    sideAction_->setShortcut(QKeySequence("B"));
    sideAction_->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    sideAction_->setToolTip("Show the debug view beside the image (B)");
    addAction(sideAction_);
    connect(sideAction_, &QAction::toggled, this, &Viewport::setSideBySide);
    toolbar_->addSeparator();
    // Esc stops in keyPressEvent, where walk mode has it first.
    stopAction_ = toolbar_->addAction("Stop");
    stopAction_->setToolTip("Stop rendering; the image stays as it is (Esc)");
    stopAction_->setEnabled(false);
    connect(stopAction_, &QAction::triggered, this, &Viewport::stopRendering);
    QAction* again = toolbar_->addAction("Render");
    again->setShortcut(QKeySequence(Qt::Key_F5));
    again->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    again->setToolTip("Render the view again, down to ε (F5)");
    addAction(again);
    connect(again, &QAction::triggered, this, &Viewport::renderAgain);

    main_ = new ViewPane(this);
    side_ = new ViewPane(this);
    main_->setObjectName("viewportMainPane");
    side_->setObjectName("viewportSidePane");
    side_->hide();
    for (ViewPane* pane : {main_, side_}) {
        pane->setFocusProxy(this);
        pane->setMouseTracking(false);
        pane->installEventFilter(this);
    }
    auto* panes = new QHBoxLayout;
    panes->setContentsMargins(0, 0, 0, 0);
    panes->setSpacing(2);
    panes->addWidget(main_, 1);
    panes->addWidget(side_, 1);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    layout->addWidget(toolbar_);
    layout->addLayout(panes, 1);

    resizeTimer_.setSingleShot(true);
    resizeTimer_.setInterval(60);
    connect(&resizeTimer_, &QTimer::timeout, this, &Viewport::restart);

    fly_.setDuration(450);
    fly_.setStartValue(0.0);
    fly_.setEndValue(1.0);
    connect(&fly_, &QVariantAnimation::valueChanged, this, [this](const QVariant& t) {
        moveCamera(interpolateCamera(flyFrom_, flyTo_, t.toDouble()), true);
    });

    playTimer_.setSingleShot(true);
    connect(&playTimer_, &QTimer::timeout, this, &Viewport::playFrame);

    walkTimer_.setInterval(16);
    connect(&walkTimer_, &QTimer::timeout, this, &Viewport::walkStep);
}

Viewport::~Viewport() {
    // The render thread first: it uses the offscreen surface (a child, deleted after this).
    delete controller_;
    controller_ = nullptr;
}

void Viewport::setScene(std::shared_ptr<const irt::SceneDescription> scene, bool cameraOnly) {
    if (scene)
        takeScene(std::move(scene), cameraOnly ? SceneUpdate::Camera : SceneUpdate::Edit);
}

void Viewport::openScene(std::shared_ptr<const irt::SceneDescription> scene) {
    if (scene)
        takeScene(std::move(scene), SceneUpdate::Document);
}

void Viewport::takeScene(std::shared_ptr<const irt::SceneDescription> scene, SceneUpdate update) {
    scene_ = scene;
    // The document's camera is adopted when something else moved it (undo, a panel): not
    // when it comes back from this viewport's own move (cameraChanged), which would stop a
    // flight at its first step.
    const bool adopt = update == SceneUpdate::Document || !documentCamera_ ||
                       (!(*documentCamera_ == scene->camera) && !(scene->camera == camera_));
    // Another document ends a playback; an edit does not, and the scene's camera it brings
    // is where the playback returns.
    if (update == SceneUpdate::Document)
        endPlayback(false, "ended: another scene was opened");
    else if (playing())
        followPlayedPath(*scene);
    documentCamera_ = scene->camera;
    if (adopt && !playing()) {
        fly_.stop();
        camera_ = scene->camera;
    }
    const std::uint64_t id = update == SceneUpdate::Document
                                 ? controller_->openScene(scene)
                                 : controller_->setScene(scene, update == SceneUpdate::Camera);
    if (update != SceneUpdate::Camera) {
        sceneRequest_ = id;
        if (!buildError_.isEmpty()) {
            buildError_.clear();
            updatePanes();  // the caption stops saying the scene cannot render
        }
    }
    requested(id);
    restart();
}

void Viewport::setCamera(const irt::CameraDesc& camera) {
    fly_.stop();
    endPlayback(false, "ended: the view was moved");
    moveCamera(camera, false);
}

void Viewport::moveCamera(const irt::CameraDesc& camera, bool notify) {
    if (camera == camera_)
        return;
    if (notify)
        endPlayback(false, "ended by a camera move");  // the move goes on from the frame shown
    camera_ = camera;
    restart();
    if (notify)
        Q_EMIT cameraChanged(camera_);
}

void Viewport::flyTo(const irt::CameraDesc& camera) {
    fly_.stop();
    endPlayback(false, "ended: the view flew elsewhere");
    flyFrom_ = camera_;
    flyTo_ = camera;
    lastMove_ = Move::Flight;
    Q_EMIT navigationStarted();
    fly_.start();
}

void Viewport::setPin(std::optional<irt::Vec3> position) {
    pin_ = position;
    main_->setPin(pin_);
    side_->setPin(pin_);
}

void Viewport::setSelectedObject(const QString& name) {
    if (name == selected_)
        return;
    selected_ = name;
    updateSelectionBox();
    updateLinetree();
    updatePanes();
}

void Viewport::setSettings(const ViewportSettings& settings) {
    if (settings == settings_)
        return;
    settings_ = settings;
    requested(controller_->setSettings(settings_));
    updatePanes();
}

void Viewport::setDebugView(DebugView view) {
    QString why;
    if (!debugViewAvailable(view, &why)) {
        Q_EMIT message("Viewport: " + why + ".");
        view = debugView_;
    }
    debugView_ = view;
    for (QAction* a : debugActions_->actions())
        if (a->data().toInt() == int(view))
            a->setChecked(true);
    controller_->setWantBase(view == DebugView::Error);
    updateLinetree();
    updatePanes();
}

void Viewport::setSideBySide(bool on) {
    sideBySide_ = on;
    {
        const QSignalBlocker block(sideAction_);
        sideAction_->setChecked(on);
    }
    side_->setVisible(on);
    updatePanes();
    resizeTimer_.start();  // the main pane changed size
}

irt::Image Viewport::currentImage() const {
    const std::shared_ptr<const Image> shown = shownImage();
    return shown ? *shown : Image();
}

std::shared_ptr<const irt::Image> Viewport::shownImage() const {
    // What the main pane shows, the latest frame; a full frame that answers the same request
    // (the same scene and camera) or a later one is the better copy. An older full frame
    // (an edit since, stopped at its preview) is not what is on screen.
    const std::shared_ptr<const ViewportFrame>& frame =
        latestFull_ && (!latest_ || latestFull_->request >= latest_->request) ? latestFull_
                                                                              : latest_;
    return frame ? std::shared_ptr<const Image>(frame, &frame->frame.frame.image) : nullptr;
}

QSize Viewport::renderSize() const {
    const QSize s = main_->size();
    return {std::max(16, s.width()), std::max(16, s.height())};
}

const irt::CameraDesc& Viewport::requestCamera() const {
    return playing() ? play_.cameras[play_.next] : camera_;
}

void Viewport::restart() {
    const QSize s = renderSize();
    requested(controller_->setView(requestCamera(), s.width(), s.height()));
}

void Viewport::requested(std::uint64_t id) {
    lastRequest_ = id;
    stopped_ = false;
    stopAction_->setEnabled(buildError_.isEmpty());  // a scene that cannot build renders nothing
}

void Viewport::stopRendering() {
    if (playing()) {
        stopPlayback();
        return;
    }
    if (stopped_)
        return;
    const bool was = controller_->stop();
    stopAction_->setEnabled(false);
    if (!was)
        return;
    stopped_ = true;
    updatePanes();  // the caption says so
    Q_EMIT renderStopped();
    Q_EMIT message(
        "Viewport: rendering stopped; F5 renders again, as does a camera move or an "
        "edit.");
}

void Viewport::renderAgain() {
    // After a failed build, F5 tries the build again (a texture may have been fixed on disk).
    if (!buildError_.isEmpty() && scene_) {
        rebuildScene();
        return;
    }
    restart();
}

void Viewport::rebuildScene() {
    if (scene_)
        setScene(scene_, false);
}

bool Viewport::rendering() const {
    return controller_->busy();
}

bool Viewport::upToDate() const {
    return !playing() && !resizeTimer_.isActive() && !controller_->busy() && latest_ &&
           latest_->refined && latest_->request >= lastRequest_;
}

void Viewport::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    resizeTimer_.start();
}

void Viewport::onFrame(std::shared_ptr<const ViewportFrame> frame) {
    if (frame->request < sceneRequest_)
        return;  // renders a state older than the last edit
    if (latest_ && frame->id < latest_->id)
        return;
    latest_ = frame;
    if (!frame->preview)
        latestFull_ = frame;
    const bool newest = frame->refined && frame->request >= lastRequest_;
    if (newest && !playing())
        stopAction_->setEnabled(false);
    // The frame the playback asked for (a frame that an edit or a resize asked for while it
    // waited to ask for the next shows, but does not count).
    const bool played = newest && playing() && !playTimer_.isActive();
    if (played) {
        play_.onScreen = int(play_.next) + 1;
        camera_ = frame->camera;  // the view is the frame on screen
    }
    updateSelectionBox();
    updateLinetree();
    updatePanes();

    const qint64 now = clock_.elapsed();
    if (!frame->preview)
        frameTimes_.append(now);
    while (!frameTimes_.isEmpty() && frameTimes_.front() < now - 1000) frameTimes_.removeFirst();

    ViewportStats s;
    const FrameResult& f = frame->frame.frame;
    s.fps = frameTimes_.size();
    s.frameMs = f.wallMs;
    s.width = f.image.width();
    s.height = f.image.height();
    s.epsilon = frame->epsilon;
    s.preview = frame->preview;
    s.refined = frame->refined;
    const double total = std::max<double>(1.0, double(s.width) * s.height);
    if (frame->mode == RenderMode::Interp) {
        s.interpolated = double(frame->frame.paths[size_t(PixelPath::Interpolate)]) / total;
        s.slow = double(frame->frame.paths[size_t(PixelPath::Slow)]) / total;
        s.fast = double(frame->frame.paths[size_t(PixelPath::Fast)]) / total;
        s.background = double(frame->frame.paths[size_t(PixelPath::Background)]) / total;
        s.interpolantsBuilt = frame->totals.interpolantsBuilt;
        s.interpolantsValid = frame->totals.interpolantsValid;
        s.linetreeBytes = frame->totals.linetreeBytes;
        s.cells = frame->totals.cells;
        s.reusedPixels = frame->frame.reusedPixels;
    } else {
        s.slow = double(f.pixels.base) / total;
        s.background = 1.0 - s.slow;
    }
    if (const EditReport* e = frame->edit.get()) {
        s.edit = true;
        s.editKind = QString::fromStdString(e->kind);
        s.editKept = e->stats.has_value();
        s.editDirect = e->direct;
        s.editApplyMs = e->diffMs + e->applyMs;
        if (e->stats) {
            s.editFindMs = e->stats->findMs;
            s.editAlive = e->stats->alive;
            s.editInvalidated = e->stats->invalidated;
            s.editReweighted = e->stats->reweighted;
            s.editRetinted = e->stats->retinted;
            s.editPixelsKept = e->stats->pixelsKept;
        }
        s.sinceEditMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                                  e->requested)
                            .count();
    }
    Q_EMIT frameStats(s);
    if (played)
        playbackShown(s);
}

void Viewport::onBase(quint64 frameId, std::shared_ptr<const irt::Image> base) {
    if (!latestFull_ || latestFull_->id != frameId)
        return;
    base_ = std::move(base);
    baseFrame_ = frameId;
    updatePanes();
}

}  // namespace irt::ui
