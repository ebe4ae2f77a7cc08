// SPDX-License-Identifier: MIT
//
// The viewport's render controller (after appleseed.studio's QtRendererController): one
// worker thread that owns the render Scene and the interpolant renderers and reports
// frames to the GUI thread as queued signals. The GUI thread never renders and never
// waits for the worker, except in the destructor.
//
// Requests (scene, camera, size, settings) overwrite one pending job; the newest wins. A
// new request cancels the frame in flight (irt::CancelToken), and a cancelled frame is
// never handed out. A job renders, in order:
//   1. a preview: the base tracer at a quarter of the size, so an edit or a camera move
//      shows on screen quickly;
//   2. base mode, or interp mode after a scene (re)build: a full-size base frame (after an
//      edit no interpolant is left to reuse, so base is the quicker first full frame);
//   3. interp mode: frames at ε·4, ε·2, then the user's ε (progressive refinement, SPEC 3),
//      each one shown as it finishes.
// InterpOptions::epsilon is fixed when an InterpRenderer is made and an interpolant's
// validity depends on it, so each ε step has its own renderer. The renderers live as long
// as the scene: a camera move keeps every step's interpolants (they are functions of the
// cell, not of the view). A scene edit builds a new Scene and new renderers, so no frame
// after an edit holds radiance of the old scene.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

// Core headers come before Qt's: oneTBB (under the linetree caches) declares members named
// `emit`, which Qt's keyword macro would break.
#include "interp/interp_renderer.h"
#include "metatypes.h"
#include "render/scene.h"
#include "viewport/viewport_types.h"

#include <QObject>
#include <QString>

namespace irt::ui {

/// One built scene and the renderers of its ε steps. Shared with the GUI thread (picking,
/// the pixel inspector, the linetree view), which only reads it.
class RenderState {
public:
    RenderState(std::shared_ptr<const SceneDescription> desc, std::uint64_t generation);

    const SceneDescription& description() const { return *desc_; }
    const Scene& scene() const { return *scene_; }
    /// Counts setScene calls that rebuilt the scene.
    std::uint64_t generation() const { return generation_; }
    /// Makes the id rasterizer of each new renderer (the fast path, SPEC 5); null: none.
    using RasterizerFactory = std::function<std::unique_ptr<IdRasterizer>(std::string* why)>;
    void setRasterizerFactory(RasterizerFactory f) { rasterizers_ = std::move(f); }
    /// The renderer of ε with a cache cap of memoryLimit bytes (0: none), made on first use
    /// (with the fast path when a rasterizer can be had); remade when the cap changes.
    std::shared_ptr<InterpRenderer> renderer(double epsilon, std::size_t memoryLimit = 0);
    /// Held by the render thread while a renderer of this state renders. With a memory cap
    /// a frame may free cells at its end, so a reader of the linetrees on another thread
    /// (the linetree view) must hold it too, and should only try (the GUI never waits).
    std::mutex& renderMutex() { return renderMutex_; }
    /// Drops the renderers of every ε not in `keep` (frames still hold theirs).
    void retain(const std::vector<double>& keep);

private:
    std::shared_ptr<const SceneDescription> desc_;
    std::uint64_t generation_;
    std::shared_ptr<const Scene> scene_;
    std::mutex mutex_;
    std::map<double, std::shared_ptr<InterpRenderer>> renderers_;
    RasterizerFactory rasterizers_;
    std::mutex renderMutex_;
};

/// A finished frame, as the GUI thread receives it.
struct ViewportFrame {
    std::uint64_t id = 0;          ///< increases with every frame handed out
    std::uint64_t request = 0;     ///< the request (camera/scene/settings change) it answers
    std::uint64_t generation = 0;  ///< the scene it shows (RenderState::generation)
    CameraDesc camera;
    RenderMode mode = RenderMode::Interp;
    double epsilon = 0.0;  ///< 0 for base frames
    bool preview = false;  ///< the quarter-size base preview
    bool refined = false;  ///< the last frame of its request
    InterpFrame frame;     ///< image and (interp frames) per-pixel paths
    InterpTotals totals;
    /// Keeps the scene alive for whoever holds the frame; declared before renderer, so the
    /// renderer (which refers to the scene) goes first.
    std::shared_ptr<RenderState> state;
    std::shared_ptr<const InterpRenderer> renderer;  ///< interp frames
};

class RenderController : public QObject {
    Q_OBJECT

public:
    explicit RenderController(QObject* parent = nullptr);
    /// Cancels the frame in flight and joins the worker.
    ~RenderController() override;

    // Each request returns its id (ViewportFrame::request of the frames answering it).

    /// A new document state: the Scene is rebuilt (on the worker) unless cameraOnly.
    std::uint64_t setScene(std::shared_ptr<const SceneDescription> scene, bool cameraOnly);
    /// The camera and image size of the next frames.
    std::uint64_t setView(const CameraDesc& camera, int width, int height);
    std::uint64_t setSettings(const ViewportSettings& settings);
    /// Also render a base frame after each refined interp frame, for the error view.
    void setWantBase(bool want);
    /// How the worker makes its OpenGL id rasterizer for the fast path (called once, on
    /// the worker thread). Set before the first scene; without it there is no fast path.
    void setRasterizerFactory(RenderState::RasterizerFactory f);

    /// Frames cancelled by a newer request so far.
    std::uint64_t cancelledFrames() const;
    /// The ε steps of a request for the user's ε (loosest first, the user's ε last).
    static std::vector<double> epsilonSteps(double epsilon);

Q_SIGNALS:
    void frameReady(std::shared_ptr<const irt::ui::ViewportFrame> frame);
    /// The base frame for the refined frame `frameId` (when setWantBase).
    void baseReady(quint64 frameId, std::shared_ptr<const irt::Image> base);
    /// Progress of the frame in flight, in [0, 1].
    void progress(double fraction);
    void message(const QString& text);

private:
    struct Request {
        std::uint64_t id = 0;
        std::shared_ptr<const SceneDescription> scene;
        bool rebuild = false;
        CameraDesc camera;
        int width = 640, height = 480;
        ViewportSettings settings;
        bool wantBase = false;
    };
    class Observer;

    /// Stores the request and cancels the frame in flight; call with mutex_ held.
    void submitLocked();
    void run();
    void loop();
    /// A forwarder to the worker's one id rasterizer, made on first use (worker thread).
    std::unique_ptr<IdRasterizer> fastPathRasterizer(std::string* why);
    /// Renders one request (`rebuilt`: its renderers are new); false when a newer one
    /// cancelled it.
    bool renderRequest(const Request& r, bool rebuilt);
    bool superseded(std::uint64_t request) const;

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    Request pending_;
    bool dirty_ = false;
    bool quit_ = false;
    /// Makes the worker's id rasterizer (set by the viewport before the first scene).
    RenderState::RasterizerFactory makeRasterizer_;
    /// Worker thread only: the GL id rasterizer every renderer shares, made and destroyed on
    /// the worker thread (a Qt context must be used on the thread that made it).
    std::shared_ptr<IdRasterizer> rasterizer_;
    bool triedRasterizer_ = false;
    std::shared_ptr<CancelToken> cancel_;
    std::uint64_t cancelled_ = 0;
    std::uint64_t nextFrame_ = 1;

    std::shared_ptr<RenderState> state_;  ///< worker thread only
    std::uint64_t generation_ = 0;        ///< worker thread only
    std::thread worker_;
};

}  // namespace irt::ui

Q_DECLARE_METATYPE(std::shared_ptr<const irt::ui::ViewportFrame>)
