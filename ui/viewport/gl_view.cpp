// SPDX-License-Identifier: MIT
#include "viewport/gl_view.h"

#include <QPainter>

#include <glm/gtc/type_ptr.hpp>

namespace irt::ui {
namespace {

// GLSL 1.10 / ES 2 style, so the shaders run on any context Mesa or a driver offers.
const char* kImageVertex = R"(
attribute vec2 position;
varying vec2 uv;
void main() {
    uv = vec2(0.5 * (position.x + 1.0), 0.5 * (1.0 - position.y));
    gl_Position = vec4(position, 0.0, 1.0);
})";
const char* kImageFragment = R"(
#ifdef GL_ES
precision mediump float;
#endif
uniform sampler2D image;
varying vec2 uv;
void main() { gl_FragColor = texture2D(image, uv); })";
const char* kLineVertex = R"(
attribute vec3 position;
uniform mat4 viewProjection;
void main() { gl_Position = viewProjection * vec4(position, 1.0); })";
const char* kLineFragment = R"(
#ifdef GL_ES
precision mediump float;
#endif
uniform vec4 colour;
void main() { gl_FragColor = colour; })";

}  // namespace

GlView::GlView(const PaneContent* content, QWidget* parent)
    : QOpenGLWidget(parent), content_(content) {}

GlView::~GlView() {
    makeCurrent();
    texture_.reset();
    quad_.destroy();
    lines_.destroy();
    doneCurrent();
}

void GlView::initializeGL() {
    initializeOpenGLFunctions();
    glReady_ = imageProgram_.addShaderFromSourceCode(QOpenGLShader::Vertex, kImageVertex) &&
               imageProgram_.addShaderFromSourceCode(QOpenGLShader::Fragment, kImageFragment) &&
               imageProgram_.link() &&
               lineProgram_.addShaderFromSourceCode(QOpenGLShader::Vertex, kLineVertex) &&
               lineProgram_.addShaderFromSourceCode(QOpenGLShader::Fragment, kLineFragment) &&
               lineProgram_.link();
    const float quad[] = {-1, -1, 1, -1, -1, 1, 1, 1};
    quad_.create();
    quad_.bind();
    quad_.allocate(quad, sizeof(quad));
    quad_.release();
    lines_.create();
    imageDirty_ = true;
}

void GlView::drawLines(const std::vector<glm::vec3>& lines, const glm::vec4& colour) {
    if (lines.empty())
        return;
    lines_.bind();
    lines_.allocate(lines.data(), int(lines.size() * sizeof(glm::vec3)));
    lineProgram_.setUniformValue("colour", QVector4D(colour.x, colour.y, colour.z, colour.w));
    const int loc = lineProgram_.attributeLocation("position");
    lineProgram_.enableAttributeArray(loc);
    lineProgram_.setAttributeBuffer(loc, GL_FLOAT, 0, 3);
    glDrawArrays(GL_LINES, 0, GLsizei(lines.size()));
    lineProgram_.disableAttributeArray(loc);
    lines_.release();
}

void GlView::paintGL() {
    glClearColor(0.12f, 0.12f, 0.13f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (!glReady_)
        return;
    const PaneContent& c = *content_;
    if (imageDirty_) {
        texture_.reset();
        if (!c.image.isNull()) {
            texture_ =
                std::make_unique<QOpenGLTexture>(c.image, QOpenGLTexture::DontGenerateMipMaps);
            texture_->setMinificationFilter(QOpenGLTexture::Linear);
            // Nearest when magnified: a preview's pixels stay visible as pixels.
            texture_->setMagnificationFilter(QOpenGLTexture::Nearest);
            texture_->setWrapMode(QOpenGLTexture::ClampToEdge);
        }
        imageDirty_ = false;
    }
    if (texture_) {
        imageProgram_.bind();
        texture_->bind(0);
        imageProgram_.setUniformValue("image", 0);
        quad_.bind();
        const int loc = imageProgram_.attributeLocation("position");
        imageProgram_.enableAttributeArray(loc);
        imageProgram_.setAttributeBuffer(loc, GL_FLOAT, 0, 2);
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        imageProgram_.disableAttributeArray(loc);
        quad_.release();
        texture_->release();
        imageProgram_.release();
    }

    const double aspect = height() > 0 ? double(width()) / height() : 1.0;
    const glm::mat4 vp = viewProjection(c.camera, aspect);
    lineProgram_.bind();
    lineProgram_.setUniformValue("viewProjection", QMatrix4x4(glm::value_ptr(vp)).transposed());
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE);  // additive: overlapping cells add up
    if (c.linetree) {
        drawLines(c.linetree->front, kFrontColour);
        drawLines(c.linetree->back, kBackColour);
    }
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    if (c.box)
        drawLines(boxEdges(*c.box), kBoxColour);
    glDisable(GL_BLEND);
    lineProgram_.release();

    QPainter p(this);
    paintMarks(p, c, size());
}

}  // namespace irt::ui
