// SPDX-License-Identifier: MIT
//
// One pane of the viewport (the image, or the debug view beside it). It owns what the
// pane shows (PaneContent) and draws it with OpenGL through a GlView child when the
// platform offers OpenGL, else with QPainter: Qt's offscreen platform (the headless tests)
// has no OpenGL, and a QOpenGLWidget there crashes Qt, so the choice is made once, by
// trying to create a context. IRT_VIEWPORT_SOFTWARE=1 forces the QPainter drawing.
// Mouse events on the GL child reach the pane (QOpenGLWidget ignores them), so the
// viewport filters the pane's events either way.
#pragma once

#include "image/image.h"
#include "viewport/pane_content.h"

#include <QWidget>

namespace irt::ui {

class GlView;

class ViewPane : public QWidget {
    Q_OBJECT

public:
    explicit ViewPane(QWidget* parent = nullptr);

    /// Whether panes draw with OpenGL in this process.
    static bool openGlAvailable();
    bool usesOpenGl() const { return gl_ != nullptr; }

    /// The image to show (linear radiance; shown clamped and sRGB-encoded).
    void setImage(const Image& image);
    /// The camera the image was rendered with; the overlays are drawn with it.
    void setCamera(const CameraDesc& camera);
    /// Linetree cells to draw over the image; null for none.
    void setLinetree(std::shared_ptr<const LinetreeGeometry> geometry);
    void setSelectionBox(std::optional<Bounds3> box);
    void setPin(std::optional<Vec3> pin);
    /// A line of text drawn in the top-left corner (what the pane shows).
    void setCaption(const QString& caption);
    /// The legend drawn in the lower-left corner; empty for none.
    void setLegend(std::vector<LegendRow> legend);

    const PaneContent& content() const { return content_; }
    /// What the pane shows now, overlays, caption and legend included, at its size.
    /// (QWidget::grab() of the window leaves out what an OpenGL pane draws with QPainter.)
    QImage grabPane();

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    void changed();

    PaneContent content_;
    GlView* gl_ = nullptr;
};

}  // namespace irt::ui
