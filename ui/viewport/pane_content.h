// SPDX-License-Identifier: MIT
//
// What one viewport pane shows: an 8-bit image (the render or a debug view) and, drawn
// with the camera the image was rendered with, the linetree cells (front faces blue, back
// faces pink, added up so that dense subdivision shows as stronger colour), the selected
// object's bounding box, the annotation pin and a caption. The GL pane (GlView) and the
// software pane (QPainter, where the platform has no OpenGL, e.g. Qt's offscreen platform
// in the tests) draw the same content; the software drawing here is also what the GL
// pane's QPainter pass uses for the pin and the caption.
#pragma once

#include <memory>
#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

// Core headers come before Qt's: oneTBB (under the linetree caches) declares members named
// `emit`, which Qt's keyword macro would break.
#include "geometry/ray.h"
#include "scene/description.h"
#include "viewport/linetree_geometry.h"

#include <QColor>
#include <QImage>
#include <QPainter>
#include <QString>

namespace irt::ui {

/// A row of the legend drawn in a pane's lower-left corner (a debug view's colours).
struct LegendRow {
    QColor colour;
    QString text;
    bool operator==(const LegendRow&) const = default;
};

struct PaneContent {
    QImage image;  ///< RGBA8888, sRGB
    CameraDesc camera;
    std::shared_ptr<const LinetreeGeometry> linetree;
    std::optional<Bounds3> box;
    std::optional<Vec3> pin;
    QString caption;
    std::vector<LegendRow> legend;
};

/// Colours of the overlays (RGBA, straight alpha).
inline constexpr glm::vec4 kFrontColour{0.2f, 0.4f, 1.0f, 0.3f};
inline constexpr glm::vec4 kBackColour{1.0f, 0.35f, 0.7f, 0.3f};
inline constexpr glm::vec4 kBoxColour{1.0f, 0.85f, 0.2f, 0.9f};

/// The combined projection · view matrix of `camera` for a pane aspect `aspect`: the same
/// pinhole as irt::Camera.
glm::mat4 viewProjection(const CameraDesc& camera, double aspect);

/// The 12 edges of a box as a line list.
std::vector<glm::vec3> boxEdges(const Bounds3& box);

/// Draws everything with QPainter (the software pane).
void paintSoftware(QPainter& p, const PaneContent& c, const QSize& size);
/// Draws the pin, the caption and the legend (both panes).
void paintMarks(QPainter& p, const PaneContent& c, const QSize& size);

}  // namespace irt::ui
