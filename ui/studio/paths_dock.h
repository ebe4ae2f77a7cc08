// SPDX-License-Identifier: MIT
//
// PathsDock: the scene's camera paths, which `irt walk` renders, and the keyframes of the
// selected one. *New path* starts one at the current camera; F2 or a double-click renames
// it. *Add keyframe* appends the current camera, a step after the last keyframe (the step
// between the last two, else 10 frames; no later than the format's last frame); *Update*
// sets the selected keyframe to the current camera; *Go to* (double-click, Enter) flies the
// viewport there; *Delete* removes it. The frame field moves the selected keyframe in time.
// Every change is one undoable edit; one the scene format refuses (frames out of order, a
// path with no keyframe) is said in the log and the panel shows the scene again.
// *Play* (Space in the lists) plays the selected path in the viewport in the number of
// frames given (one per keyframe unit unless changed, as `irt walk`), and stops it; playing
// makes no edit (Viewport::playPath). It is enabled once a viewport is attached.
#pragma once

#include <QDoubleSpinBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QWidget>
#include <functional>
#include <optional>

#include "edit/scene_edits.h"
#include "scene/description.h"

namespace irt::studio {

class StudioDocument;

class PathsDock : public QWidget {
    Q_OBJECT
public:
    PathsDock(StudioDocument* doc, QWidget* parent = nullptr);

    QListWidget* paths() const { return paths_; }
    QListWidget* keyframes() const { return keys_; }
    QDoubleSpinBox* frame() const { return frame_; }
    /// The frames a playback of the selected path renders.
    QSpinBox* playFrames() const { return playFrames_; }
    QPushButton* playButton() const { return play_; }
    /// Adds a path named path, path_2, ... with one keyframe at the scene's camera; false if
    /// refused.
    bool newPath();
    /// Appends a keyframe at the scene's camera to the selected path; false if refused.
    bool addKeyframe();
    /// Lets Play ask a viewport to play (attachViewport).
    void setPlayable(bool on);

    // What the viewport says of a playback.
    void playbackStarted(const QString& path, int frames);
    void playbackFrame(int frame, int frames);
    void playbackEnded();

Q_SIGNALS:
    /// The user asked to look through a keyframe (the scene's field of view).
    void keyframeChosen(const irt::CameraDesc& camera);
    /// Play: the selected path, in `frames` frames.
    void playRequested(const irt::PathDesc& path, int frames);
    /// Play again while a path plays: stop it.
    void stopRequested();

private:
    void refresh();
    void showPath();
    void showKeyframe();
    /// The Play button's text and state, and the frame count of the path selected.
    void showPlay();
    std::optional<size_t> pathIndex() const;
    std::optional<size_t> keyIndex() const;
    std::string pathPointer() const;
    /// Applies the patch (or the one `build` makes, which may throw Error to refuse with a
    /// reason) as one step, then shows the scene: the edit's result, or, refused, what it was.
    bool edit(const std::function<Json()>& build, const QString& label);
    bool edit(const Json& patch, const QString& label);

    StudioDocument* doc_;
    QListWidget *paths_, *keys_;
    QPushButton *deletePath_, *addKey_, *updateKey_, *goToKey_, *deleteKey_;
    QDoubleSpinBox* frame_;
    QLabel* camera_;
    QPushButton* play_;
    QSpinBox* playFrames_;
    QLabel* playState_;
    bool playable_ = false;
    bool playing_ = false;
    QString playingPath_;  ///< the path the viewport plays, as it was named when it started
    /// The path whose frame count the field shows, and the count it offered: the field
    /// follows the path's span until the user types another.
    QString framesOf_;
    int offeredFrames_ = 0;
    QString keysOf_;  ///< the path whose keyframes the list shows
    bool editing_ = false;
};

}  // namespace irt::studio
