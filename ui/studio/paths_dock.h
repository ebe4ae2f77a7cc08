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
#pragma once

#include <QDoubleSpinBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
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
    /// Adds a path named path, path_2, ... with one keyframe at the scene's camera; false if
    /// refused.
    bool newPath();
    /// Appends a keyframe at the scene's camera to the selected path; false if refused.
    bool addKeyframe();

Q_SIGNALS:
    /// The user asked to look through a keyframe (the scene's field of view).
    void keyframeChosen(const irt::CameraDesc& camera);

private:
    void refresh();
    void showPath();
    void showKeyframe();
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
    QString keysOf_;  ///< the path whose keyframes the list shows
    bool editing_ = false;
};

}  // namespace irt::studio
