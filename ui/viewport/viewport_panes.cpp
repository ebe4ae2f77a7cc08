// SPDX-License-Identifier: MIT
//
// What the viewport's panes show: the newest frame, the debug view chosen (in the main pane
// or beside the image), its legend and caption, the selected object's box and, in the
// Linetree view, its cells.
#include <memory>
#include <optional>
#include <vector>

#include "interp/debug_views.h"
#include "viewport/linetree_geometry.h"
#include "viewport/view_pane.h"
#include "viewport/viewport.h"

namespace irt::ui {
namespace {

/// Debug view `name`'s legend for the pane: its colours as the pane shows them (sRGB), and
/// for the paths view each row's share of the frame.
std::vector<LegendRow> legendRows(const char* name, const InterpFrame& frame) {
    std::vector<LegendRow> rows;
    for (const LegendEntry& e : debugViewLegend(name, frame)) {
        QString text = QString::fromStdString(e.label);
        if (e.fraction >= 0.0)
            text += e.fraction > 0.0 && e.fraction < 0.0005
                        ? QStringLiteral("  <0.1%")
                        : QStringLiteral("  %1%").arg(100.0 * e.fraction, 0, 'f', 1);
        rows.push_back(
            {QColor(encodeSrgb8(e.colour.x), encodeSrgb8(e.colour.y), encodeSrgb8(e.colour.z)),
             text});
    }
    return rows;
}

}  // namespace

void Viewport::updateSelectionBox() {
    std::optional<Bounds3> box;
    if (latest_ && !selected_.isEmpty())
        for (const SceneObject& o : latest_->state->scene().objects())
            if (QString::fromStdString(o.name) == selected_)
                box = o.bounds();
    main_->setSelectionBox(box);
    side_->setSelectionBox(box);
}

void Viewport::updateLinetree() {
    if (debugView_ != DebugView::Linetree || !latestFull_ || !latestFull_->renderer) {
        linetree_.reset();
        return;
    }
    // The render thread may be rendering with this renderer (and, under a memory cap,
    // freeing cells at the end of its frame): read only while it is not, and never wait.
    // After an edit the renderer has moved to the new scene: no linetree until its frame.
    std::unique_lock<std::mutex> reading;
    bool busy = false;
    const InterpRenderer* renderer = latestFull_->lockRenderer(reading, &busy);
    if (busy) {
        QTimer::singleShot(30, this, [this] {
            updateLinetree();
            updatePanes();
        });
        return;
    }
    linetree_.reset();
    if (!renderer)
        return;
    const auto& objects = latestFull_->state->scene().objects();
    for (size_t i = 0; i < objects.size(); ++i)
        if (QString::fromStdString(objects[i].name) == selected_)
            linetree_ =
                std::make_shared<LinetreeGeometry>(linetreeGeometry(*renderer, int(i), true));
}

QString Viewport::frameCaption() const {
    if (!latest_)
        return stopped_ ? "stopped" : "rendering…";
    const QString what = latest_->preview ? QString("preview")
                         : latest_->mode == RenderMode::Base
                             ? QString("base")
                             : QString("ε %1").arg(latest_->epsilon);
    if (playing())
        return what + (play_.onScreen == 0 ? QString(" · path %1: rendering frame 1 of %2")
                                                 .arg(play_.path)
                                                 .arg(play_.cameras.size())
                                           : QString(" · path %1, frame %2 of %3")
                                                 .arg(play_.path)
                                                 .arg(play_.onScreen)
                                                 .arg(play_.cameras.size()));
    if (latest_->refined)
        return what;
    return what + (stopped_ ? " (stopped)" : latest_->preview ? "" : " (refining)");
}

void Viewport::updatePanes() {
    if (!buildError_.isEmpty() || !latest_) {
        // Nothing of this scene to show (yet): no image, no overlays of an older one.
        for (ViewPane* pane : {main_, side_}) {
            pane->setImage(Image());
            pane->setLinetree(nullptr);
            pane->setSelectionBox(std::nullopt);
            pane->setLegend({});
            pane->setCaption(buildError_.isEmpty() ? frameCaption()
                                                   : "cannot render this scene: " + buildError_);
        }
        return;
    }
    const ViewportFrame& f = *latest_;
    // The debug image, and what to say when there is none for this frame.
    std::optional<Image> debug;
    QString caption;
    std::vector<LegendRow> legend;  ///< the debug image's colours
    const ViewportFrame* full = latestFull_.get();
    const bool interp = full && full->mode == RenderMode::Interp && full == &f;
    switch (debugView_) {
        case DebugView::None:
            break;
        case DebugView::Paths:
        case DebugView::Bound:
            if (interp) {
                const char* name = debugView_ == DebugView::Paths ? "paths" : "bound";
                debug = irt::debugView(name, full->frame, nullptr, full->epsilon);
                legend = legendRows(name, full->frame);
                caption = name;
            } else {
                caption = "waits for an interp frame";
            }
            break;
        case DebugView::Error:
            if (interp && base_ && baseFrame_ == full->id) {
                debug = irt::debugView("error", full->frame, base_.get(), full->epsilon);
                legend = legendRows("error", full->frame);
                caption = "error against base";
            } else {
                caption = interp ? "error: rendering base…" : "waits for an interp frame";
            }
            break;
        case DebugView::Linetree:
            caption = selected_.isEmpty() ? "linetree: select an object"
                      : !linetree_        ? "linetree: waits for an interp frame"
                                   : QString("linetree of %1: %2 cells with a valid interpolant")
                                         .arg(selected_)
                                         .arg(linetree_->cells);
            break;
        case DebugView::Reprojection:
        case DebugView::Spans: {
            const bool spans = debugView_ == DebugView::Spans;
            if (!interp) {
                caption = "waits for an interp frame";
            } else if (full->frame.ids.empty() && !spans) {
                caption = "reprojection: nothing reprojected yet (move the camera)";
            } else {
                const char* name = spans ? "spans" : "reprojection";
                debug = irt::debugView(name, full->frame, nullptr, full->epsilon);
                legend = legendRows(name, full->frame);
                caption = spans ? "spans" : "reprojection buffer";
            }
            break;
        }
    }
    const bool overlay = debugView_ == DebugView::Linetree;
    ViewPane* debugPane = sideBySide_ ? side_ : main_;
    main_->setCamera(f.camera);
    side_->setCamera(f.camera);
    main_->setImage(f.frame.frame.image);
    main_->setLinetree(nullptr);
    main_->setCaption(frameCaption());
    // Only a debug image has a legend (legendRows is called with it).
    (debugPane == main_ ? side_ : main_)->setLegend({});
    debugPane->setLegend(std::move(legend));
    if (debugView_ != DebugView::None) {
        if (sideBySide_)
            side_->setImage(f.frame.frame.image);
        if (debug)
            debugPane->setImage(*debug);
        debugPane->setLinetree(overlay ? linetree_ : nullptr);
        debugPane->setCaption(sideBySide_ ? caption : frameCaption() + " · " + caption);
    } else if (sideBySide_) {
        side_->setImage(f.frame.frame.image);
        side_->setLinetree(nullptr);
        side_->setCaption("no debug view");
    }
}

}  // namespace irt::ui
