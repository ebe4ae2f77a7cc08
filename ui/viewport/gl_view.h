// SPDX-License-Identifier: MIT
//
// The OpenGL drawing of a viewport pane: the image as a texture filling the widget, then
// the linetree cells and the selection box as 3D lines with the image's camera (additive
// blending for the cells, so dense subdivision shows), then the pin and caption with
// QPainter. It draws the PaneContent its ViewPane owns.
#pragma once

#include <memory>

#include "viewport/pane_content.h"

#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLTexture>
#include <QOpenGLWidget>

namespace irt::ui {

class GlView : public QOpenGLWidget, protected QOpenGLFunctions {
    Q_OBJECT

public:
    GlView(const PaneContent* content, QWidget* parent);
    ~GlView() override;

    /// The content's image changed: upload it again at the next paint.
    void imageChanged() { imageDirty_ = true; }

protected:
    void initializeGL() override;
    void paintGL() override;

private:
    void drawLines(const std::vector<glm::vec3>& lines, const glm::vec4& colour);

    const PaneContent* content_;
    bool imageDirty_ = true;
    bool glReady_ = false;
    std::unique_ptr<QOpenGLTexture> texture_;
    QOpenGLShaderProgram imageProgram_, lineProgram_;
    QOpenGLBuffer quad_{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer lines_{QOpenGLBuffer::VertexBuffer};
};

}  // namespace irt::ui
