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

/// One frame's figures for the Render statistics panel.
struct RenderStats {
    QString renderer;      ///< "base preview", "interpolants", ...
    double fps = 0.0;      ///< frames per second over the last frames
    double frameMs = 0.0;  ///< wall time of the last frame
    int width = 0, height = 0;
    QVector<std::pair<QString, double>> pathFractions;  ///< fraction of pixels per path
    double epsilon = 0.0;                               ///< the error bound in force
    double memoryBytes = 0.0;  ///< memory held by interpolants and linetrees
    qint64 interpolants = 0;   ///< interpolants built so far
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
