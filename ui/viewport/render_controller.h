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
//   2. base mode, or interp mode for a new scene or after an edit that kept few
//      interpolants: a full-size base frame (with little to reuse, base is the quicker
//      first full frame);
//   3. interp mode: frames at ε·4, ε·2, then the user's ε (progressive refinement, SPEC 3),
//      each one shown as it finishes. After an edit whose renderer at the user's ε kept
//      most of its interpolants (EditStats: invalidated < alive / 2) or most of the last
//      frame's pixels (the user's-ε renderer keeps them, InterpOptions::reusePixels:
//      pixelsKept over half the image), steps 2 and 3 are one frame at the user's ε: it
//      reuses the survivors, so it is exact to ε and comes sooner than a base frame, and a
//      loose 4ε frame would only show a worse image first.
// In playback (setPlayback) a request is one frame of a camera path: no preview and no
// coarser steps, only the frame at the user's ε (or base), as `irt walk` renders it.
// InterpOptions::epsilon is fixed when an InterpRenderer is made and an interpolant's
// validity depends on it, so each ε step has its own renderer. A camera move keeps every
// step's interpolants (they are functions of the cell, not of the view).
//
// Edits (SPEC 8). setScene(desc, false) builds the new Scene on the worker, compares it
// with the current state's (diffScenes) and moves the current state's renderers onto it
// (InterpRenderer::applyEdit, which drops exactly the interpolants the edit may change), so
// no frame after an edit holds radiance of the old scene and the rest is kept.
//
// Ownership. A RenderState holds one description, its Scene and the renderers now on that
// Scene. Each renderer sits in a box with a shared_ptr to the Scene it refers to, and
// whoever holds the renderer (a state, or a frame through an aliasing shared_ptr) holds the
// box: a renderer never outlives its scene. On an edit the worker
//   a. builds the new state (new Scene) while the old one stays current;
//   b. locks the old state's renderMutex, marks the old state handedOn and takes its
//      renderers (so no reader of an old frame is inside a renderer as it moves);
//   c. under the new state's renderMutex, calls applyEdit on each renderer, and only then
//      points the box at the new Scene (the old Scene, held by the old state, lives until
//      every applyEdit has returned);
//   d. makes the new state current and drops the old one (frames may still hold it).
// Frames handed to the GUI hold a shared_ptr to their RenderState (its Scene and
// description stay valid for picking and the pixel inspector) and to the renderer that
// made them. After an edit that renderer belongs to a newer state and refers to a newer
// scene, so the GUI reads a frame's renderer (its linetrees) only through
// ViewportFrame::lockRenderer: under the frame's state's renderMutex, tried, never waited
// for, and null once the state is handedOn. The worker renders with a renderer only under
// the renderMutex of the state that owns it, so the GUI's reads never overlap a frame, an
// eviction sweep or an applyEdit.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

// Core headers come before Qt's: oneTBB (under the linetree caches) declares members named
// `emit`, which Qt's keyword macro would break.
#include "edit/scene_change.h"
#include "interp/interp_renderer.h"
#include "metatypes.h"
#include "render/scene.h"
#include "viewport/viewport_types.h"

#include <QObject>
#include <QString>

namespace irt::ui {

/// One built scene and the renderers now on it. Shared with the GUI thread (picking, the
/// pixel inspector, the linetree view), which only reads it.
class RenderState {
public:
    /// Builds the Scene of `desc` (on the worker: it may take a while).
    RenderState(std::shared_ptr<const SceneDescription> desc, std::uint64_t generation);

    const SceneDescription& description() const { return *desc_; }
    /// The description's canonical JSON, written once with the scene, for diffScenes: a
    /// state is compared twice, after its edit and before the next.
    const nlohmann::json& json() const { return json_; }
    const Scene& scene() const { return *scene_; }
    /// Counts setScene calls that rebuilt the scene.
    std::uint64_t generation() const { return generation_; }
    /// Makes the id rasterizer of each new renderer (the fast path, SPEC 5); null: none.
    using RasterizerFactory = std::function<std::unique_ptr<IdRasterizer>(std::string* why)>;
    void setRasterizerFactory(RasterizerFactory f) { rasterizers_ = std::move(f); }
    /// The renderer of ε with a cache cap of memoryLimit bytes (0: none), light
    /// re-weighting on edits and the cost model's threshold (empty: InterpOptions' default)
    /// as given, made on first use (with the fast path when a rasterizer can be had);
    /// remade when the cap, the re-weighting or the threshold differ.
    std::shared_ptr<InterpRenderer> renderer(double epsilon, std::size_t memoryLimit = 0,
                                             bool reweightLights = true,
                                             std::optional<double> minPixels = {});
    /// Whether renderer(epsilon, memoryLimit, reweightLights, minPixels) would return one
    /// already made.
    bool hasRenderer(double epsilon, std::size_t memoryLimit, bool reweightLights,
                     std::optional<double> minPixels = {});
    /// Moves the renderers of `old`, the state before an edit, onto this state's scene
    /// (InterpRenderer::applyEdit with `change`, diffScenes of the two states): takes them
    /// under old's renderMutex and marks old handedOn, then applies the edit under this
    /// state's renderMutex. Returns each moved renderer's EditStats by ε. A renderer whose
    /// applyEdit throws is left out (a fresh one is made on first use); *failure says why.
    std::map<double, EditStats> adoptRenderers(RenderState& old, const SceneChange& change,
                                               std::string* failure);
    /// Held by the render thread while a renderer of this state renders or takes an edit.
    /// With a memory cap a frame may free cells at its end, so a reader of the linetrees on
    /// another thread (the linetree view) must hold it too, and should only try (the GUI
    /// never waits).
    std::mutex& renderMutex() { return renderMutex_; }
    /// Whether this state's renderers went to a newer state (an edit): they then refer to
    /// that state's scene, and frames of this one must not read them. Read under
    /// renderMutex.
    bool handedOn() const { return handedOn_; }
    /// Drops the renderers of every ε not in `keep` (frames still hold theirs).
    void retain(const std::vector<double>& keep);
    /// After a render threw: its renderers may be half-made, so they go, and frames that
    /// hold this state read none of them from now on (handedOn).
    void retire();

private:
    struct Box;

    std::shared_ptr<const SceneDescription> desc_;
    nlohmann::json json_;
    std::uint64_t generation_;
    std::shared_ptr<const Scene> scene_;
    std::mutex mutex_;  ///< guards renderers_
    std::map<double, std::shared_ptr<Box>> renderers_;
    RasterizerFactory rasterizers_;
    std::mutex renderMutex_;
    bool handedOn_ = false;  ///< guarded by renderMutex_
};

/// What an edit did, carried by the frames that follow it up to the refined one.
struct EditReport {
    std::string kind;  ///< SceneChange::kind() ("material", "light colour", ...)
    /// The EditStats of the renderer at the user's ε; none when there was none to move (a
    /// new scene, base mode so far, or an edit the renderer could not take).
    std::optional<EditStats> stats;
    int renderers = 0;     ///< renderers moved onto the new scene (one per ε step made)
    double buildMs = 0.0;  ///< building the new Scene (and its canonical JSON)
    double diffMs = 0.0;   ///< diffScenes
    double applyMs = 0.0;  ///< every renderer's applyEdit together
    /// The first full frame is interp at the user's ε (most interpolants survived), not
    /// base followed by the ε steps.
    bool direct = false;
    std::chrono::steady_clock::time_point requested;  ///< when setScene was called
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
    /// The edit this frame follows (every frame from the edit up to its first refined
    /// frame); null otherwise.
    std::shared_ptr<const EditReport> edit;
    /// Keeps the scene alive for whoever holds the frame.
    std::shared_ptr<RenderState> state;
    /// The renderer of interp frames (it keeps the scene it refers to alive). After an edit
    /// it refers to a newer scene than `state`'s: read it only through lockRenderer.
    std::shared_ptr<const InterpRenderer> renderer;

    /// The renderer for reading its linetrees on the GUI thread, with `lock` holding
    /// state->renderMutex() (tried, never waited for): null when the frame has none, when
    /// the lock is busy (*busy = true: try again later), or when an edit has since moved
    /// the renderer to a newer scene (state->handedOn()).
    const InterpRenderer* lockRenderer(std::unique_lock<std::mutex>& lock,
                                       bool* busy = nullptr) const;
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
    /// Another document (opened, new, recovered): the Scene is built afresh and the current
    /// renderers are dropped, not moved onto it, so nothing is reported as an edit.
    std::uint64_t openScene(std::shared_ptr<const SceneDescription> scene);
    /// The camera and image size of the next frames.
    std::uint64_t setView(const CameraDesc& camera, int width, int height);
    std::uint64_t setSettings(const ViewportSettings& settings);
    /// Also render a base frame after each refined interp frame, for the error view.
    void setWantBase(bool want);
    /// Playback of a camera path (Viewport::playPath): while on, each request renders one
    /// frame only, at the user's ε (base mode: one base frame), with no preview and no
    /// coarser steps, as `irt walk` renders its frames; the fast path reprojects the last
    /// one. Takes effect with the next request.
    void setPlayback(bool on);
    /// How the worker makes its OpenGL id rasterizer for the fast path (called once, on
    /// the worker thread). Set before the first scene; without it there is no fast path.
    void setRasterizerFactory(RenderState::RasterizerFactory f);

    /// Stops rendering (the studio's Esc): cancels the frame in flight and drops a request
    /// not yet started, so nothing more is handed out until the next request. A scene
    /// rebuild that was asked for still happens with that request. Returns whether anything
    /// was rendering or waiting to.
    bool stop();
    /// Whether a request is rendering or waiting to (false once the worker is idle).
    bool busy() const;
    /// Frames cancelled by a newer request, or by stop(), so far.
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
    /// The scene of `request` cannot be built (a texture that does not decode, an object
    /// beyond the coordinates irt traces): `text` names the file and the place. Nothing is
    /// shown until a later scene builds; camera moves meanwhile do not retry it, and a
    /// setScene(…, false) does (the same scene again, after a texture was fixed on disk).
    /// A render that throws (out of memory) is reported here too, and drops the renderers.
    void buildFailed(quint64 request, const QString& text);

private:
    struct Request {
        std::uint64_t id = 0;
        std::shared_ptr<const SceneDescription> scene;
        bool rebuild = false;
        bool fresh = false;  ///< openScene since the worker last took a request
        CameraDesc camera;
        int width = 640, height = 480;
        ViewportSettings settings;
        bool wantBase = false;
        bool playback = false;                         ///< one frame at the user's ε (setPlayback)
        std::chrono::steady_clock::time_point edited;  ///< the last setScene that rebuilds
    };
    class Observer;

    /// Stores the request and cancels the frame in flight; call with mutex_ held.
    void submitLocked();
    /// setScene and openScene: a new scene for the next request, to rebuild or not, and to
    /// build afresh (another document) or not.
    std::uint64_t submitScene(std::shared_ptr<const SceneDescription> scene, bool rebuild,
                              bool fresh);
    void run();
    void loop();
    /// A forwarder to the worker's one id rasterizer, made on first use (worker thread).
    std::unique_ptr<IdRasterizer> fastPathRasterizer(std::string* why);
    /// Makes state_ the state of r.scene: moves the renderers of the current state onto
    /// it (an edit) or, for the first scene and for openScene, makes it afresh; sets edit_.
    /// False when the scene cannot be built.
    bool rebuild(const Request& r);
    /// Renders one request; false when a newer one cancelled it.
    bool renderRequest(const Request& r);
    bool superseded(std::uint64_t request) const;

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    Request pending_;
    bool dirty_ = false;
    bool rendering_ = false;  ///< the worker is on a request (guarded by mutex_)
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
    /// Worker thread only: the last build failed (so there is no state_); requests that ask
    /// for no rebuild render nothing while it holds.
    bool buildFailed_ = false;
    /// Worker thread only: the last edit, until a refined frame after it is handed out.
    std::shared_ptr<const EditReport> edit_;
    /// Worker thread only: no full-size frame of state_ has been handed out yet (so the next
    /// request opens with base, or with the user's ε after an edit that kept most).
    bool firstFullFrame_ = false;
    std::uint64_t generation_ = 0;  ///< worker thread only
    std::thread worker_;
};

}  // namespace irt::ui

Q_DECLARE_METATYPE(std::shared_ptr<const irt::ui::ViewportFrame>)
