// SPDX-License-Identifier: MIT
#include "viewport/view_pane.h"

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QPainter>

#include "viewport/gl_view.h"

namespace irt::ui {

bool ViewPane::openGlAvailable() {
    static const bool available = [] {
        if (qEnvironmentVariableIntValue("IRT_VIEWPORT_SOFTWARE") != 0)
            return false;
        QOpenGLContext context;
        if (!context.create())
            return false;
        QOffscreenSurface surface;
        surface.setFormat(context.format());
        surface.create();
        return surface.isValid() && context.makeCurrent(&surface);
    }();
    return available;
}

ViewPane::ViewPane(QWidget* parent) : QWidget(parent) {
    setMinimumSize(64, 48);
    setAttribute(Qt::WA_OpaquePaintEvent);
    if (openGlAvailable()) {
        gl_ = new GlView(&content_, this);
        gl_->setFocusProxy(this);
    }
}

void ViewPane::changed() {
    if (gl_)
        gl_->update();
    else
        update();
}

void ViewPane::setImage(const Image& image) {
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
    content_.image = std::move(q);
    if (gl_)
        gl_->imageChanged();
    changed();
}

void ViewPane::setCamera(const CameraDesc& camera) {
    content_.camera = camera;
    changed();
}

void ViewPane::setLinetree(std::shared_ptr<const LinetreeGeometry> geometry) {
    content_.linetree = std::move(geometry);
    changed();
}

void ViewPane::setSelectionBox(std::optional<Bounds3> box) {
    content_.box = box;
    changed();
}

void ViewPane::setPin(std::optional<Vec3> pin) {
    content_.pin = pin;
    changed();
}

void ViewPane::setCaption(const QString& caption) {
    content_.caption = caption;
    changed();
}

void ViewPane::setLegend(std::vector<LegendRow> legend) {
    if (legend == content_.legend)
        return;
    content_.legend = std::move(legend);
    changed();
}

QImage ViewPane::grabPane() {
    if (gl_)
        return gl_->grabFramebuffer();
    QImage out(size(), QImage::Format_RGB32);
    QPainter p(&out);
    paintSoftware(p, content_, size());
    return out;
}

void ViewPane::paintEvent(QPaintEvent*) {
    if (gl_)
        return;
    QPainter p(this);
    paintSoftware(p, content_, size());
}

void ViewPane::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    if (gl_)
        gl_->setGeometry(rect());
}

}  // namespace irt::ui
