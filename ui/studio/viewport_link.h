// SPDX-License-Identifier: MIT
//
// The values that pass between the main window and the viewport (ui/viewport/): what the
// viewport reports about its frames, and where an annotation asks it to look.
#pragma once

#include <QMetaType>
#include <QString>
#include <QVector>
#include <optional>
#include <utility>

#include "metatypes.h"
#include "scene/description.h"

namespace irt::studio {

/// What the last scene edit (undo and redo included) did to the interpolants.
struct EditSummary {
    QString kind;            ///< "material", "light colour", "object moved", ...
    bool kept = false;       ///< the renderers were moved onto the edited scene
    bool direct = false;     ///< the first full frame was interp at ε (no base frame first)
    double findMs = 0.0;     ///< finding the affected interpolants
    double applyMs = 0.0;    ///< the whole incremental update (diff and every ε step)
    qint64 alive = 0;        ///< valid interpolants before the edit
    qint64 invalidated = 0;  ///< of those, dropped
    qint64 reweighted = 0;   ///< of those, kept by re-weighting light colours
    qint64 retinted = 0;     ///< of those, kept by bounding them for a new diffuse colour
    qint64 pixelsKept = 0;   ///< of the last frame's pixels, still exact (taken as they are)
    double latencyMs = 0.0;  ///< from the edit to this frame
    bool refined = false;    ///< the frame is the refined one: latencyMs is the final figure
};

/// One frame's figures for the Render statistics panel.
struct RenderStats {
    QString renderer;      ///< "base preview", "interpolants", ...
    double fps = 0.0;      ///< frames per second over the last frames
    double frameMs = 0.0;  ///< wall time of the last frame
    int width = 0, height = 0;
    QVector<std::pair<QString, double>> pathFractions;  ///< fraction of pixels per path
    double epsilon = 0.0;                               ///< the error bound in force
    double memoryBytes = 0.0;         ///< memory held by interpolants and linetrees
    qint64 interpolants = 0;          ///< interpolants built so far
    std::optional<EditSummary> edit;  ///< the frame follows an edit (up to the refined one)
};

/// An annotation the user selected: its saved view, if any, and its pin.
struct AnnotationFocus {
    QString id;
    std::optional<CameraDesc> view;  ///< the camera of the annotation's saved view
    QString object;                  ///< the object it is pinned to (display name), or empty
    std::optional<Vec3> position;    ///< the world point it is pinned to, or none
};

}  // namespace irt::studio

Q_DECLARE_METATYPE(irt::studio::RenderStats)
Q_DECLARE_METATYPE(irt::studio::AnnotationFocus)
