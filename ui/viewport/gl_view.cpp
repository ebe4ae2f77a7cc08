// SPDX-License-Identifier: MIT
#include "viewport/gl_view.h"

#include <QPainter>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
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

GlView::GlView(QWidget* parent) : QOpenGLWidget(parent) {
    setMinimumSize(64, 48);
}

GlView::~GlView() {
    makeCurrent();
    texture_.reset();
    quad_.destroy();
    lines_.destroy();
    doneCurrent();
}

void GlView::setImage(const Image& image) {
    QImage q(image.width(), image.height(), QImage::Format_RGBA8888);
    for (int j = 0; j < image.height(); ++j) {
        uchar* row = q.scanLine(j);
        for (int i = 0; i < image.width(); ++i) {
            const glm::vec3& c = image.at(i, j);
            row[4 * i + 0] = encodeSrgb8(c.x);
            row[4 * i + 1] = encodeSrgb8(c.y);
            row[4 * i + 2] = encodeSrgb8(c.z);
            row[4 * i + 3] = 255;
        }
    }
    image_ = std::move(q);
    imageDirty_ = true;
    update();
}

void GlView::setCamera(const CameraDesc& camera) {
    camera_ = camera;
    update();
}

void GlView::setLinetree(std::shared_ptr<const LinetreeGeometry> geometry) {
    linetree_ = std::move(geometry);
    update();
}

void GlView::setSelectionBox(std::optional<Bounds3> box) {
    box_ = box;
    update();
}

void GlView::setPin(std::optional<Vec3> pin) {
    pin_ = pin;
    update();
}

void GlView::setCaption(const QString& caption) {
    caption_ = caption;
    update();
}

glm::mat4 GlView::viewProjection(const CameraDesc& c, double aspect) {
    // The same pinhole as irt::Camera: look from eye at target, vertical fov, square pixels.
    const double dist = std::max(glm::length(c.eye - c.target), 1e-6);
    const glm::dmat4 view = glm::lookAt(c.eye, c.target, c.up);
    const glm::dmat4 proj =
        glm::perspective(glm::radians(c.fovYDeg), aspect, 1e-3 * dist, 1e4 * dist);
    return glm::mat4(proj * view);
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

void GlView::drawLines(const std::vector<glm::vec3>& lines, const glm::vec4& colour, float width) {
    if (lines.empty())
        return;
    lines_.bind();
    lines_.allocate(lines.data(), int(lines.size() * sizeof(glm::vec3)));
    lineProgram_.setUniformValue("colour", QVector4D(colour.x, colour.y, colour.z, colour.w));
    const int loc = lineProgram_.attributeLocation("position");
    lineProgram_.enableAttributeArray(loc);
    lineProgram_.setAttributeBuffer(loc, GL_FLOAT, 0, 3);
    glLineWidth(width);
    glDrawArrays(GL_LINES, 0, GLsizei(lines.size()));
    lineProgram_.disableAttributeArray(loc);
    lines_.release();
}

void GlView::paintGL() {
    glClearColor(0.12f, 0.12f, 0.13f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (!glReady_)
        return;
    if (imageDirty_ && !image_.isNull()) {
        texture_ = std::make_unique<QOpenGLTexture>(image_, QOpenGLTexture::DontGenerateMipMaps);
        texture_->setMinificationFilter(QOpenGLTexture::Linear);
        // Nearest when magnified: a preview's pixels stay visible as pixels.
        texture_->setMagnificationFilter(QOpenGLTexture::Nearest);
        texture_->setWrapMode(QOpenGLTexture::ClampToEdge);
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
    const glm::mat4 vp = viewProjection(camera_, aspect);
    lineProgram_.bind();
    lineProgram_.setUniformValue("viewProjection", QMatrix4x4(glm::value_ptr(vp)).transposed());
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE);  // additive: overlapping cells add up
    if (linetree_) {
        drawLines(linetree_->front, {0.25f, 0.45f, 1.0f, 0.55f}, 1.0f);
        drawLines(linetree_->back, {1.0f, 0.45f, 0.75f, 0.55f}, 1.0f);
    }
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    if (box_) {
        std::vector<glm::vec3> edges;
        for (int a = 0; a < 8; ++a)
            for (int axis = 0; axis < 3; ++axis)
                if (!((a >> axis) & 1)) {
                    edges.emplace_back(box_->corner(a));
                    edges.emplace_back(box_->corner(a | (1 << axis)));
                }
        drawLines(edges, {1.0f, 0.85f, 0.2f, 0.9f}, 1.5f);
    }
    glDisable(GL_BLEND);
    lineProgram_.release();

    if (pin_ || !caption_.isEmpty()) {
        QPainter p(this);
        p.setRenderHint(QPainter::Antialiasing);
        if (pin_) {
            const glm::vec4 clip = vp * glm::vec4(glm::vec3(*pin_), 1.0f);
            if (clip.w > 0.0f) {
                const QPointF at((clip.x / clip.w * 0.5 + 0.5) * width(),
                                 (0.5 - clip.y / clip.w * 0.5) * height());
                p.setPen(QPen(Qt::black, 3));
                p.setBrush(QColor(255, 210, 40));
                p.drawEllipse(at, 7, 7);
                p.drawLine(at + QPointF(0, 7), at + QPointF(0, 18));
            }
        }
        if (!caption_.isEmpty()) {
            p.setPen(Qt::white);
            p.drawText(QPointF(8, 18), caption_);
        }
    }
}

}  // namespace irt::ui
