// SPDX-License-Identifier: MIT
//
// The viewport's playback of a camera path (Viewport::playPath): the frames of `irt walk`,
// shown one after the other in the main pane. The GUI thread asks for each frame once the
// last is on screen; the render thread renders it at the user's ε only (the controller's
// playback mode), so every frame shown is exact to ε and the fast path reprojects it from
// the frame before.
#include <algorithm>
#include <utility>

#include "render/camera_path.h"
#include "viewport/viewport.h"

namespace irt::ui {

void Viewport::playPath(const irt::PathDesc& path, int frames) {
    const QString name = QString::fromStdString(path.name);
    if (!scene_ || path.keyframes.empty() || frames < 1) {
        Q_EMIT message(QString("Viewport: path '%1' has nothing to play.").arg(name));
        return;
    }
    if (!buildError_.isEmpty()) {
        Q_EMIT message(QString("Viewport: cannot play path '%1': the scene cannot render (%2).")
                           .arg(name, buildError_));
        return;
    }
    if (playing())
        endPlayback(false, "another path started");
    fly_.stop();
    setWalkMode(false);
    play_ = Playback{};
    play_.path = name;
    play_.cameras = playbackCameras(path, *scene_, frames);
    play_.clock.start();
    controller_->setPlayback(true);
    Q_EMIT playbackStarted(name, frames);
    playFrame();
}

std::vector<irt::CameraDesc> Viewport::playbackCameras(const irt::PathDesc& path,
                                                       const irt::SceneDescription& scene,
                                                       int frames) {
    // Field of view, and up where a keyframe gives none, are the scene's (cameraOnPath).
    std::vector<irt::CameraDesc> cameras;
    cameras.reserve(size_t(frames));
    for (int k = 0; k < frames; ++k)
        cameras.push_back(irt::cameraOnPath(path, scene.camera, irt::pathTime(path, k, frames)));
    return cameras;
}

void Viewport::followPlayedPath(const irt::SceneDescription& scene) {
    // The path as edited (its keyframes, the scene camera's field of view), in as many
    // frames; a path deleted or renamed plays on as it was.
    for (const irt::PathDesc& p : scene.paths)
        if (QString::fromStdString(p.name) == play_.path && !p.keyframes.empty()) {
            play_.cameras = playbackCameras(p, scene, int(play_.cameras.size()));
            return;
        }
}

void Viewport::playFrame() {
    play_.lastAskedMs = play_.clock.elapsed();
    // camera_ stays the frame on screen (navigation goes on from it); the request is for
    // the next one, even when it is that camera: this frame is rendered at ε.
    restart();
    updatePanes();
}

void Viewport::playbackShown(const ViewportStats& s) {
    play_.lastShownMs = play_.clock.elapsed();
    play_.width = s.width;
    play_.height = s.height;
    play_.fast += s.fast;
    play_.interpolated += s.interpolated;
    play_.slow += s.slow;
    play_.background += s.background;
    play_.interp = play_.interp && s.epsilon > 0.0;
    const int frames = int(play_.cameras.size());
    Q_EMIT playbackFrame(int(play_.next) + 1, frames);
    if (int(play_.next) + 1 == frames) {
        endPlayback(true, QString());
        return;
    }
    ++play_.next;
    // Frames are asked for kPlaybackFrameMs apart at least, so they come no faster; a frame
    // that took longer to render is followed at once.
    playTimer_.start(
        int(std::max<qint64>(0, kPlaybackFrameMs - (play_.clock.elapsed() - play_.lastAskedMs))));
}

void Viewport::stopPlayback() {
    if (playing())
        endPlayback(true, "stopped");
}

void Viewport::endPlayback(bool restoreCamera, const QString& why) {
    if (!playing())
        return;
    playTimer_.stop();
    controller_->setPlayback(false);
    const Playback done = std::exchange(play_, Playback{});
    const int frames = int(done.cameras.size());
    // What was played, as `irt walk` would sum it up.
    QString text = why.isEmpty()
                       ? QString("Viewport: played path '%1': %2 frames").arg(done.path).arg(frames)
                       : QString("Viewport: playback of path '%1' %2 after %3 of %4 frames")
                             .arg(done.path, why)
                             .arg(done.onScreen)
                             .arg(frames);
    if (done.onScreen > 0) {
        const double seconds = std::max(1e-3, done.lastShownMs / 1000.0);
        const double n = done.onScreen;
        text += QString(" at %1×%2 in %3 s (%4 frames a second)")
                    .arg(done.width)
                    .arg(done.height)
                    .arg(seconds, 0, 'f', 2)
                    .arg(n / seconds, 0, 'f', 1);
        if (done.interp)
            text += QString("; pixels fast %1%, interpolated %2%, slow %3%, background %4%")
                        .arg(100.0 * done.fast / n, 0, 'f', 1)
                        .arg(100.0 * done.interpolated / n, 0, 'f', 1)
                        .arg(100.0 * done.slow / n, 0, 'f', 1)
                        .arg(100.0 * done.background / n, 0, 'f', 1);
    }
    Q_EMIT message(text + ".");
    if (restoreCamera && documentCamera_)
        camera_ = *documentCamera_;
    // A frame played is at the user's ε already, so the frame on screen stays when it is of
    // the view and nothing is on its way; otherwise the view renders (and the frame that
    // was asked for, of a camera the view no longer has, is dropped).
    if (!(latest_ && latest_->refined && latest_->camera == camera_) || controller_->busy())
        restart();
    stopAction_->setEnabled(controller_->busy());
    updatePanes();
    Q_EMIT playbackEnded();
}

}  // namespace irt::ui
