// SPDX-License-Identifier: MIT
//
// The studio's ray-traced viewport. It shows the interpolant (or base) render of the
// document as it refines, lets the user navigate and pick, and shows the debug views.
//
// How it fits. The main window hands it each new document state (setScene) and the user's
// preferences (setSettings); the viewport answers with Qt signals only: the picked object,
// the camera after a navigation, each frame's statistics, pixel-inspector reports and log
// messages. Rendering happens on RenderController's worker thread; the GUI thread only
// uploads finished frames as textures (GlView) and never waits for a render.
//
// Navigation (main pane): orbit = left drag, pan = middle drag or Shift + left drag,
// dolly = wheel; F toggles walk mode (W A S D move, Q E down and up, drag to look, Esc
// leaves). Esc (outside walk mode) or the toolbar's Stop stops rendering where it is; F5
// or Render renders again, as does any camera move, edit or setting. A click without a
// drag picks the object under the cursor and inspects the pixel. Debug views: the toolbar or the
// keys 0–6 (None, Paths, Error, Bound, Reprojection, Spans, Linetree); B toggles the side-by-side
// pane.
//
// Playback (playPath, viewport_playback.cpp): a camera path of the scene plays in the main
// pane frame by frame, each at the user's ε, without moving the scene's camera.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <vector>

// Core headers come before Qt's: oneTBB (under the linetree caches) declares members named
// `emit`, which Qt's keyword macro would break.
#include "viewport/render_controller.h"
#include "viewport/viewport_types.h"

#include <QElapsedTimer>
#include <QList>
#include <QPoint>
#include <QTimer>
#include <QVariantAnimation>
#include <QWidget>

class QAction;
class QActionGroup;
class QToolBar;

namespace irt::ui {

class ViewPane;
struct LinetreeGeometry;

class Viewport : public QWidget {
    Q_OBJECT

public:
    explicit Viewport(QWidget* parent = nullptr);
    ~Viewport() override;

    /// A new document state (an edit, an undo or a redo). Unless cameraOnly, the render
    /// Scene is rebuilt and the renderers are moved onto it, dropping exactly the
    /// interpolants the edit may change (RenderController), so no frame shown afterwards
    /// holds radiance of the old state; frames of the old state still in flight are
    /// discarded. The frame in
    /// flight is cancelled and rendering restarts. The viewport takes scene->camera when
    /// it differs from the previous state's camera (or for the first scene); otherwise it
    /// keeps the camera the user navigated to.
    void setScene(std::shared_ptr<const irt::SceneDescription> scene, bool cameraOnly);
    /// Another document (opened, new, recovered): its camera, and a Scene built afresh
    /// without the last document's renderers (RenderController::openScene).
    void openScene(std::shared_ptr<const irt::SceneDescription> scene);
    /// Moves the camera at once (no cameraChanged signal) and restarts rendering.
    void setCamera(const irt::CameraDesc& camera);
    irt::CameraDesc camera() const { return camera_; }
    /// Flies to `camera` in a short eased animation (cameraChanged on every step).
    void flyTo(const irt::CameraDesc& camera);
    /// Highlights an annotation pin at a world position; nullopt hides it.
    void setPin(std::optional<irt::Vec3> position);
    /// Outlines the object named `name` and shows its linetree in the Linetree view;
    /// empty for none.
    void setSelectedObject(const QString& name);
    void setSettings(const ViewportSettings& settings);
    const ViewportSettings& settings() const { return settings_; }

    /// Shows a debug view (in the main pane, or beside the image when side by side).
    /// Views the renderer cannot provide (see debugViewAvailable) are refused with a message.
    void setDebugView(DebugView view);
    DebugView debugView() const { return debugView_; }
    void setSideBySide(bool on);
    bool sideBySide() const { return sideBySide_; }
    /// Whether the renderer provides `view`; if not, why. Every view is provided now; the
    /// question stays for views a renderer may lack.
    static bool debugViewAvailable(DebugView view, QString* why = nullptr);

    /// The latest full-size image (linear radiance), for export; empty before the first.
    irt::Image currentImage() const;
    /// currentImage() without a copy: it shares the frame's image (null before the first),
    /// so keeping it for every frame costs nothing.
    std::shared_ptr<const irt::Image> shownImage() const;
    /// The newest full-size frame shown (null before the first): its image, camera, state
    /// and renderer (read the renderer through ViewportFrame::lockRenderer).
    std::shared_ptr<const ViewportFrame> latestFullFrame() const { return latestFull_; }
    /// The size frames are rendered at: the main pane's size in pixels.
    QSize renderSize() const;
    bool walkMode() const { return walk_; }
    /// A mouse button is held in a pane: a drag's pauses do not end its gesture.
    bool dragging() const { return button_ != Qt::NoButton; }
    void setWalkMode(bool on);
    /// Stops rendering: the frame in flight is cancelled and the image on screen stays
    /// (renderStopped). The next camera move, edit, setting or renderAgain starts again.
    void stopRendering();
    /// Renders the current view again, from its preview down to the user's ε; after a scene
    /// that could not be built, builds it again first (rebuildScene).
    void renderAgain();
    /// Builds the scene again from its files (a texture rewritten on disk) and renders it,
    /// as after an edit: the interpolants the new texels reach are dropped (diffScenes
    /// compares them), the rest are kept.
    void rebuildScene();
    /// Whether a frame is being rendered or is about to be.
    bool rendering() const;
    /// Whether the pane shows the refined frame of the last request and nothing more is
    /// on its way (no frame rendering, no resize waiting to ask for one, no path playing).
    bool upToDate() const;

    /// Plays a camera path in the main pane, as `irt walk` renders it: `frames` frames that
    /// sample the path evenly (pathTime, cameraOnPath on the scene's camera), each rendered
    /// once at the user's ε (RenderController::setPlayback), so the fast path reprojects
    /// each frame from the one before. The next frame is asked for once the last is shown,
    /// and no sooner than kPlaybackFrameMs after the last was asked for. Playing makes no
    /// edit: camera() is the frame on screen, the scene's camera stays, and when the playback
    /// ends (its last frame, stopPlayback, Esc or Stop, walk mode, a scene that stops
    /// building) the view goes back to it. A navigation, a flight, setCamera or another
    /// document ends it where it is. An edit meanwhile renders at the frame being played, and
    /// the frames to come follow the path as edited. The log gets a summary of what was
    /// played.
    void playPath(const irt::PathDesc& path, int frames);
    /// Ends the playback and goes back to the scene's camera (nothing if none plays).
    void stopPlayback();
    bool playing() const { return !play_.cameras.empty(); }
    /// Frames of a playback are asked for no closer than this (about 30 a second at most).
    static constexpr int kPlaybackFrameMs = 33;

    QSize sizeHint() const override { return {640, 480}; }

Q_SIGNALS:
    /// The object a click picked (SceneObject::name), or an empty string for background.
    void objectPicked(const QString& name);
    /// The camera after the user navigated, or during flyTo; not after setCamera/setScene.
    void cameraChanged(const irt::CameraDesc& camera);
    /// A gesture began that moves the camera on its own: a mouse press in a pane (a drag may
    /// follow), a flight (flyTo), or the first wheel notch or walking step after another
    /// kind of move. Its moves are one undo step, apart from those before it.
    void navigationStarted();
    /// After every frame shown.
    void frameStats(const irt::ui::ViewportStats& stats);
    /// How far the frame being rendered is (0 to 1, in steps of at least 2%): each pass of
    /// the refinement (preview, base, ε·4, ε·2, ε) runs from 0 to 1 in turn.
    void renderProgress(double fraction);
    /// Rendering was stopped (stopRendering) before the frame at the user's ε.
    void renderStopped();
    /// The pixel a click inspected.
    void pixelInspected(const irt::ui::PixelReport& report);
    /// A line for the log.
    void message(const QString& text);
    /// A path started playing (playPath), in `frames` frames.
    void playbackStarted(const QString& path, int frames);
    /// Frame `frame` (from 1) of the `frames` of the path playing is on screen.
    void playbackFrame(int frame, int frames);
    /// The playback ended: every frame played, or stopped.
    void playbackEnded();
    /// The scene last set cannot be built (RenderController::buildFailed): the panes are
    /// empty and say so until a scene that builds is set.
    void buildFailed(const QString& text);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void focusOutEvent(QFocusEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    /// What a new scene is to the viewport: the same document's camera, its edit, or
    /// another document.
    enum class SceneUpdate { Camera, Edit, Document };
    void takeScene(std::shared_ptr<const irt::SceneDescription> scene, SceneUpdate update);
    void onFrame(std::shared_ptr<const ViewportFrame> frame);
    void onBase(quint64 frameId, std::shared_ptr<const irt::Image> base);
    /// Sets the camera, restarts rendering and optionally tells the world.
    void moveCamera(const irt::CameraDesc& camera, bool notify);
    void restart();
    /// Notes a request just made of the controller (rendering goes on, Stop applies).
    void requested(std::uint64_t id);
    /// Puts the latest frame and the chosen debug view into the panes.
    void updatePanes();
    void updateLinetree();
    void updateSelectionBox();
    void clicked(const QPoint& panePos);
    void walkStep();
    /// The cameras of `frames` frames of `path` in `scene`.
    static std::vector<irt::CameraDesc> playbackCameras(const irt::PathDesc& path,
                                                        const irt::SceneDescription& scene,
                                                        int frames);
    /// An edit while playing: the frames to come follow the path as edited.
    void followPlayedPath(const irt::SceneDescription& scene);
    /// Asks for the playback's frame play_.next (at the size of the main pane).
    void playFrame();
    /// The camera the next request renders: the playback's frame asked for, else camera_.
    const irt::CameraDesc& requestCamera() const;
    /// The refined frame of the newest request arrived while playing: counts it and asks for
    /// the next one, or ends the playback after the last.
    void playbackShown(const ViewportStats& s);
    /// Ends the playback (`why` completes the log's summary); back to the scene's camera
    /// when `restoreCamera`, otherwise the view stays where it is.
    void endPlayback(bool restoreCamera, const QString& why);
    double sceneSize() const;
    QString frameCaption() const;

    RenderController* controller_ = nullptr;
    QToolBar* toolbar_ = nullptr;
    QActionGroup* debugActions_ = nullptr;
    QAction* sideAction_ = nullptr;
    QAction* stopAction_ = nullptr;
    ViewPane* main_ = nullptr;
    ViewPane* side_ = nullptr;

    std::shared_ptr<const irt::SceneDescription> scene_;
    std::optional<irt::CameraDesc> documentCamera_;
    irt::CameraDesc camera_;
    ViewportSettings settings_;
    DebugView debugView_ = DebugView::None;
    bool sideBySide_ = false;
    QString selected_;
    std::optional<irt::Vec3> pin_;

    std::uint64_t sceneRequest_ = 0;  ///< frames answering older requests show an old scene
    /// stopRendering ran, and no request since: progress still queued is not shown.
    bool stopped_ = false;
    std::uint64_t lastRequest_ = 0;                ///< the newest request made of the controller
    std::shared_ptr<const ViewportFrame> latest_;  ///< the newest frame shown
    QString buildError_;  ///< why the scene last set cannot be built; empty when it can
    std::shared_ptr<const ViewportFrame> latestFull_;  ///< the newest non-preview frame
    std::shared_ptr<const irt::Image> base_;           ///< base render of baseFrame_
    quint64 baseFrame_ = 0;
    std::shared_ptr<const LinetreeGeometry> linetree_;
    QList<qint64> frameTimes_;  ///< ms since clock_ of recent frames, for fps
    QElapsedTimer clock_;

    QTimer resizeTimer_;
    QVariantAnimation fly_;
    irt::CameraDesc flyFrom_, flyTo_;
    // Mouse state.
    QPoint press_, last_;
    Qt::MouseButton button_ = Qt::NoButton;
    bool dragged_ = false;
    /// The kind of the last move the user made, so that a move of another kind starts a
    /// gesture of its own (navigationStarted).
    enum class Move { None, Drag, Wheel, Walk, Flight };
    Move lastMove_ = Move::None;
    /// Notes a move of `kind`: one of another kind than the last starts a gesture.
    void moveOfKind(Move kind);
    /// The camera path playing (playPath); no cameras: none.
    struct Playback {
        QString path;
        std::vector<irt::CameraDesc> cameras;  ///< one for each frame
        size_t next = 0;                       ///< the frame asked for
        QElapsedTimer clock;                   ///< since the first frame was asked for
        qint64 lastShownMs = 0;                ///< clock's time when the last frame was shown
        qint64 lastAskedMs = 0;                ///< clock's time when the last frame was asked for
        int onScreen = 0;  ///< the frame on screen, from 1 (0: none yet), so the frames shown
        double fast = 0, interpolated = 0, slow = 0, background = 0;  ///< sums of fractions
        bool interp = true;  ///< every frame shown was an interp frame
        int width = 0, height = 0;
    };
    Playback play_;
    QTimer playTimer_;  ///< asks for the next frame, kPlaybackFrameMs after the last
    // Walk mode.
    bool walk_ = false;
    std::set<int> keys_;
    QTimer walkTimer_;
    QElapsedTimer walkClock_;
};

}  // namespace irt::ui
