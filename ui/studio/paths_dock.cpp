// SPDX-License-Identifier: MIT
#include "studio/paths_dock.h"

#include <QFormLayout>
#include <QGroupBox>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <set>

#include "edit/scene_edits.h"
#include "render/camera_path.h"
#include "scene/load.h"
#include "studio/document.h"
#include "studio/widgets.h"
#include "util/error.h"

namespace irt::studio {

namespace {

constexpr double kFirstStep = 10.0;  ///< frames between a path's first two keyframes

/// A keyframe of `camera`, up included, so that it does not follow later edits of the
/// scene's camera.
Json keyframeJson(double frame, const CameraDesc& camera) {
    return Json{{"frame", frame},
                {"eye", vec3Json(camera.eye)},
                {"target", vec3Json(camera.target)},
                {"up", vec3Json(camera.up)}};
}

}  // namespace

PathsDock::PathsDock(StudioDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* pathsBox = new QGroupBox(tr("Paths"), this);
    paths_ = new QListWidget(pathsBox);
    paths_->setObjectName("pathList");
    auto* newPath = new QPushButton(tr("New path"), pathsBox);
    newPath->setObjectName("newPath");
    newPath->setToolTip(tr("A path with one keyframe at the current camera"));
    deletePath_ = new QPushButton(tr("Delete"), pathsBox);
    deletePath_->setObjectName("deletePath");
    play_ = new QPushButton(tr("Play"), pathsBox);
    play_->setObjectName("playPath");
    auto* playBox = new QWidget(pathsBox);
    auto* playForm = new QFormLayout(playBox);
    playForm->setContentsMargins(0, 0, 0, 0);
    playFrames_ = makeWholeField(1, kMaxPathFrames, playBox);
    playFrames_->setObjectName("playFrames");
    playFrames_->setToolTip(tr("Frames the playback renders, spread evenly over the path"));
    playState_ = new QLabel(playBox);
    playState_->setObjectName("playState");
    playForm->addRow(tr("Frames"), playFrames_);
    playForm->addRow(playState_);
    layOutListDock(pathsBox, paths_, {newPath, deletePath_, play_}, playBox);
    addKeyFor(paths_, QKeySequence::Delete, deletePath_);

    auto* keysBox = new QGroupBox(tr("Keyframes"), this);
    keys_ = new QListWidget(keysBox);
    keys_->setObjectName("keyframeList");
    addKey_ = new QPushButton(tr("Add"), keysBox);
    addKey_->setObjectName("addKeyframe");
    addKey_->setToolTip(tr("Append the current camera, a step after the last keyframe"));
    updateKey_ = new QPushButton(tr("Update"), keysBox);
    updateKey_->setObjectName("updateKeyframe");
    updateKey_->setToolTip(tr("Set the selected keyframe to the current camera"));
    goToKey_ = new QPushButton(tr("Go to"), keysBox);
    goToKey_->setObjectName("goToKeyframe");
    deleteKey_ = new QPushButton(tr("Delete"), keysBox);
    deleteKey_->setObjectName("deleteKeyframe");
    auto* editor = new QWidget(keysBox);
    auto* form = new QFormLayout(editor);
    form->setContentsMargins(0, 0, 0, 0);
    // The scene format's range. A frame finer than the field's 6 decimals shows rounded; the
    // scene keeps it exact until the field is edited.
    frame_ = makeNumberField(-kMaxKeyframe, kMaxKeyframe, editor);
    frame_->setObjectName("keyframeFrame");
    frame_->setSingleStep(1.0);
    camera_ = new QLabel(editor);
    camera_->setWordWrap(true);
    camera_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    form->addRow(tr("Frame"), frame_);
    form->addRow(camera_);
    layOutListDock(keysBox, keys_, {addKey_, updateKey_, goToKey_, deleteKey_}, editor);
    addKeyFor(keys_, QKeySequence::Delete, deleteKey_);
    for (QListWidget* list : {paths_, keys_}) addKeyFor(list, Qt::Key_Space, play_);

    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(pathsBox, 1);
    layout->addWidget(keysBox, 2);

    connect(newPath, &QPushButton::clicked, this, &PathsDock::newPath);
    connect(deletePath_, &QPushButton::clicked, this, [this] {
        if (const auto p = pathIndex())
            edit(removeValuePatch(doc_->json(), pathPointer()),
                 tr("Delete path %1").arg(currentName(paths_)));
    });
    makeRenameable(
        paths_, doc_, tr("path"),
        [this](const std::string& from, const std::string& to) {
            const auto& all = doc_->description().paths;
            for (size_t i = 0; i < all.size(); ++i)
                if (all[i].name == from)
                    return setValuePatch(doc_->json(), "/paths/" + std::to_string(i) + "/name", to);
            throw Error("no path named '" + from + "'");
        },
        [this] { refresh(); });
    connect(paths_, &QListWidget::currentRowChanged, this, &PathsDock::showPath);
    connect(play_, &QPushButton::clicked, this, [this] {
        if (playing_) {
            Q_EMIT stopRequested();
            return;
        }
        if (const auto p = pathIndex(); p && playable_)
            Q_EMIT playRequested(doc_->description().paths[*p], playFrames_->value());
    });

    connect(addKey_, &QPushButton::clicked, this, &PathsDock::addKeyframe);
    connect(updateKey_, &QPushButton::clicked, this, [this] {
        const auto p = pathIndex();
        const auto k = keyIndex();
        if (!p || !k)
            return;
        const double frame = doc_->description().paths[*p].keyframes[*k].frame;
        edit(setValuePatch(doc_->json(), pathPointer() + "/keyframes/" + std::to_string(*k),
                           keyframeJson(frame, doc_->description().camera)),
             tr("Update keyframe of %1").arg(currentName(paths_)));
    });
    auto goTo = [this] {
        const auto p = pathIndex();
        const auto k = keyIndex();
        if (!p || !k)
            return;
        const KeyframeDesc& key = doc_->description().paths[*p].keyframes[*k];
        CameraDesc camera = doc_->description().camera;
        camera.eye = key.eye;
        camera.target = key.target;
        if (key.up)
            camera.up = *key.up;
        Q_EMIT keyframeChosen(camera);
    };
    connect(goToKey_, &QPushButton::clicked, this, goTo);
    connect(keys_, &QListWidget::itemActivated, this, goTo);
    connect(deleteKey_, &QPushButton::clicked, this, [this] {
        const auto p = pathIndex();
        const auto k = keyIndex();
        if (!p || !k)
            return;
        const std::string key = pathPointer() + "/keyframes/" + std::to_string(*k);
        edit(
            [&] {
                if (doc_->description().paths[*p].keyframes.size() == 1)
                    throw Error("a path keeps at least one keyframe; delete the path instead");
                return removeValuePatch(doc_->json(), key);
            },
            tr("Delete keyframe of %1").arg(currentName(paths_)));
    });
    connect(frame_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (const auto k = keyIndex())
            edit(setValuePatch(doc_->json(),
                               pathPointer() + "/keyframes/" + std::to_string(*k) + "/frame", v),
                 tr("Keyframe frame of %1").arg(currentName(paths_)));
    });
    connect(keys_, &QListWidget::currentRowChanged, this, &PathsDock::showKeyframe);
    refreshOnChange(this, doc_, {"paths"}, &editing_, [this] { refresh(); });
    refresh();
}

bool PathsDock::newPath() {
    std::set<std::string> taken;
    for (const PathDesc& p : doc_->description().paths) taken.insert(p.name);
    const std::string name = uniqueName("path", taken);
    const Json path = {{"name", name},
                       {"keyframes", Json::array({keyframeJson(0.0, doc_->description().camera)})}};
    if (!edit(appendPatch(doc_->json(), "/paths", path),
              tr("New path %1").arg(QString::fromStdString(name))))
        return false;
    selectName(paths_, QString::fromStdString(name));
    return true;
}

bool PathsDock::addKeyframe() {
    const auto p = pathIndex();
    if (!p)
        return false;
    const std::vector<KeyframeDesc>& keys = doc_->description().paths[*p].keyframes;
    const size_t n = keys.size();
    const double last = keys.back().frame;
    const double step = n >= 2 ? last - keys[n - 2].frame : kFirstStep;
    // Rounded as the frame field shows it, so that steps of 0.1 stay 0.1 apart in the file;
    // no further than the scene format allows.
    const double frame = std::min(std::round((last + step) * 1e6) / 1e6, kMaxKeyframe);
    const bool added = edit(
        [&] {
            if (!(frame > last))
                throw Error("the path ends at the last frame a keyframe may have (" +
                            std::to_string(long(kMaxKeyframe)) + ")");
            return appendPatch(doc_->json(), pathPointer() + "/keyframes",
                               keyframeJson(frame, doc_->description().camera));
        },
        tr("Add keyframe to %1").arg(currentName(paths_)));
    if (!added)
        return false;
    keys_->setCurrentRow(keys_->count() - 1);
    return true;
}

std::optional<size_t> PathsDock::pathIndex() const {
    const int row = paths_->currentRow();
    if (row < 0 || size_t(row) >= doc_->description().paths.size())
        return std::nullopt;
    return size_t(row);
}

std::optional<size_t> PathsDock::keyIndex() const {
    const auto p = pathIndex();
    const int row = keys_->currentRow();
    if (!p || row < 0 || size_t(row) >= doc_->description().paths[*p].keyframes.size())
        return std::nullopt;
    return size_t(row);
}

std::string PathsDock::pathPointer() const {
    return "/paths/" + std::to_string(paths_->currentRow());
}

bool PathsDock::edit(const std::function<Json()>& build, const QString& label) {
    editing_ = true;
    const bool ok = doc_->applyEdit(build, label);
    editing_ = false;
    refresh();  // refused: the scene as it is; done: the lists and the frame field follow
    return ok;
}

bool PathsDock::edit(const Json& patch, const QString& label) {
    return edit([&] { return patch; }, label);
}

void PathsDock::refresh() {
    std::vector<std::string> names;
    for (const PathDesc& p : doc_->description().paths) names.push_back(p.name);
    fillNamedList(paths_, names);
    showPath();
}

void PathsDock::setPlayable(bool on) {
    playable_ = on;
    showPlay();
}

void PathsDock::playbackStarted(const QString& path, int frames) {
    playing_ = true;
    playingPath_ = path;
    playState_->setText(tr("%1: rendering frame 1 of %2").arg(path).arg(frames));
    showPlay();
}

void PathsDock::playbackFrame(int frame, int frames) {
    playState_->setText(tr("%1: frame %2 of %3").arg(playingPath_).arg(frame).arg(frames));
}

void PathsDock::playbackEnded() {
    playing_ = false;
    playState_->clear();
    showPlay();
}

void PathsDock::showPlay() {
    const auto p = pathIndex();
    play_->setText(playing_ ? tr("Stop") : tr("Play"));
    play_->setEnabled(playing_ || (playable_ && p));
    play_->setToolTip(playing_ ? tr("Stop the playback; the view goes back to the camera (Space)")
                      : playable_ ? tr("Play the path in the viewport, each frame at ε (Space)")
                                  : tr("Playing needs the viewport"));
    const QString path = currentName(paths_);
    if (!p) {
        framesOf_.clear();
        return;
    }
    // One frame per keyframe unit, as `irt walk` renders by default, until the user types
    // another count for this path.
    const int offer =
        std::clamp(defaultFrameCount(doc_->description().paths[*p]), 1, kMaxPathFrames);
    if (path != framesOf_ || playFrames_->value() == offeredFrames_)
        playFrames_->setValue(offer);
    framesOf_ = path;
    offeredFrames_ = offer;
}

void PathsDock::showPath() {
    const auto p = pathIndex();
    deletePath_->setEnabled(p.has_value());
    addKey_->setEnabled(p.has_value());
    showPlay();
    // The selected keyframe stays only while the list shows the same path's keyframes.
    const QString path = currentName(paths_);
    const int keep = path == keysOf_ ? keys_->currentRow() : 0;
    keysOf_ = path;
    {
        QSignalBlocker block(keys_);
        keys_->clear();
        if (p)
            for (const KeyframeDesc& k : doc_->description().paths[*p].keyframes)
                keys_->addItem(
                    tr("frame %1: eye %2").arg(k.frame, 0, 'g', 10).arg(vec3Text(k.eye)));
        keys_->setCurrentRow(std::min(std::max(keep, keys_->count() ? 0 : -1), keys_->count() - 1));
    }
    showKeyframe();
}

void PathsDock::showKeyframe() {
    const auto p = pathIndex();
    const auto k = keyIndex();
    for (QWidget* w : std::initializer_list<QWidget*>{updateKey_, goToKey_, deleteKey_, frame_})
        w->setEnabled(k.has_value());
    QSignalBlocker block(frame_);
    if (!k) {
        frame_->setValue(0.0);
        camera_->clear();
        return;
    }
    const KeyframeDesc& key = doc_->description().paths[*p].keyframes[*k];
    frame_->setValue(key.frame);
    camera_->setText(tr("eye %1, looking at %2%3")
                         .arg(vec3Text(key.eye), vec3Text(key.target))
                         .arg(key.up ? tr(", up %1").arg(vec3Text(*key.up)) : QString()));
}

}  // namespace irt::studio
