// SPDX-License-Identifier: MIT
//
// One pane of the viewport: a QOpenGLWidget that draws an image (the render or a debug
// view) as a texture filling the pane, and over it, in 3D with the camera the image was
// rendered with, the linetree cells (front faces blue, back faces pink, blended so that
// dense subdivision shows as stronger colour), the selected object's bounding box and the
// annotation pin.
#pragma once

#include <optional>
#include <vector>

#include <glm/mat4x4.hpp>

// Core headers come before Qt's: oneTBB (under the linetree caches) declares members named
// `emit`, which Qt's keyword macro would break.
#include "geometry/ray.h"
#include "image/image.h"
#include "scene/description.h"
#include "viewport/linetree_geometry.h"

#include <QImage>
#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLTexture>
#include <QOpenGLWidget>

namespace irt::ui {

class GlView : public QOpenGLWidget, protected QOpenGLFunctions {
    Q_OBJECT

public:
    explicit GlView(QWidget* parent = nullptr);
    ~GlView() override;

    /// The image to show (linear radiance; shown clamped and sRGB-encoded).
    void setImage(const Image& image);
    /// The camera the image was rendered with; the overlays are drawn with it.
    void setCamera(const CameraDesc& camera);
    /// Linetree cells to draw over the image; null for none.
    void setLinetree(std::shared_ptr<const LinetreeGeometry> geometry);
    void setSelectionBox(std::optional<Bounds3> box);
    void setPin(std::optional<Vec3> pin);
    /// A line of text drawn in the top-left corner (e.g. what the pane shows).
    void setCaption(const QString& caption);

    /// The 8-bit image last set (what the pane shows under the overlays).
    const QImage& image() const { return image_; }
    /// The combined projection · view matrix of `camera` for a pane aspect `aspect`.
    static glm::mat4 viewProjection(const CameraDesc& camera, double aspect);

protected:
    void initializeGL() override;
    void paintGL() override;

private:
    void drawLines(const std::vector<glm::vec3>& lines, const glm::vec4& colour, float width);

    QImage image_;
    bool imageDirty_ = false;
    CameraDesc camera_;
    std::shared_ptr<const LinetreeGeometry> linetree_;
    std::optional<Bounds3> box_;
    std::optional<Vec3> pin_;
    QString caption_;

    bool glReady_ = false;
    std::unique_ptr<QOpenGLTexture> texture_;
    QOpenGLShaderProgram imageProgram_, lineProgram_;
    QOpenGLBuffer quad_{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer lines_{QOpenGLBuffer::VertexBuffer};
};

}  // namespace irt::ui
