// SPDX-License-Identifier: MIT
#include "viewport/pane_content.h"

#include <algorithm>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>

namespace irt::ui {
namespace {

QColor qcolour(const glm::vec4& c) {
    return QColor::fromRgbF(c.x, c.y, c.z, c.w);
}

/// Draws a line list, clipped to the near side of the camera (w > 0 in clip space).
void paintLines(QPainter& p, const std::vector<glm::vec3>& lines, const glm::mat4& vp,
                const QSize& size, const glm::vec4& colour) {
    p.setPen(QPen(qcolour(colour), 1.0));
    const float nearW = 1e-4f;
    auto toScreen = [&](const glm::vec4& c) {
        return QPointF((c.x / c.w * 0.5 + 0.5) * size.width(),
                       (0.5 - c.y / c.w * 0.5) * size.height());
    };
    for (size_t k = 0; k + 1 < lines.size(); k += 2) {
        glm::vec4 a = vp * glm::vec4(lines[k], 1.0f), b = vp * glm::vec4(lines[k + 1], 1.0f);
        if (a.w < nearW && b.w < nearW)
            continue;
        if (a.w < nearW)
            a = a + (b - a) * ((nearW - a.w) / (b.w - a.w));
        else if (b.w < nearW)
            b = b + (a - b) * ((nearW - b.w) / (a.w - b.w));
        p.drawLine(toScreen(a), toScreen(b));
    }
}

/// The legend in the lower-left corner, on a dark panel: a swatch and a line of text a row.
/// In a small pane the text is elided to its width, and the rows that do not fit under the
/// caption's line are left out (the last ones: the paths view's smallest shares).
void paintLegend(QPainter& p, const std::vector<LegendRow>& legend, const QSize& size) {
    const QFontMetrics fm = p.fontMetrics();
    const int row = fm.height() + 2, swatch = fm.height() - 4, pad = 6;
    const int maxText = size.width() - 16 - 3 * pad - swatch;
    const int rows =
        std::min(int(legend.size()), (size.height() - 16 - 2 * row - 2 * pad + 2) / row);
    if (maxText < 4 * fm.averageCharWidth() || rows < 1)
        return;
    int textWidth = 0;
    for (int k = 0; k < rows; ++k)
        textWidth = std::max(textWidth, fm.horizontalAdvance(legend[size_t(k)].text));
    textWidth = std::min(textWidth, maxText);
    const int w = pad + swatch + pad + textWidth + pad, h = pad + rows * row + pad - 2;
    const QRect panel(8, size.height() - 8 - h, w, h);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 170));
    p.drawRoundedRect(panel, 4, 4);
    int y = panel.top() + pad;
    for (int k = 0; k < rows; ++k) {
        const LegendRow& r = legend[size_t(k)];
        const QRect box(panel.left() + pad, y + (row - 2 - swatch) / 2, swatch, swatch);
        p.setPen(QColor(200, 200, 200));
        p.setBrush(r.colour);
        p.drawRect(box);
        p.setPen(Qt::white);
        p.drawText(QRect(box.right() + pad, y, textWidth + pad, row - 2),
                   Qt::AlignLeft | Qt::AlignVCenter,
                   fm.elidedText(r.text, Qt::ElideRight, textWidth));
        y += row;
    }
}

}  // namespace

glm::mat4 viewProjection(const CameraDesc& c, double aspect) {
    const double dist = std::max(glm::length(c.eye - c.target), 1e-6);
    const glm::dmat4 view = glm::lookAt(c.eye, c.target, c.up);
    const glm::dmat4 proj =
        glm::perspective(glm::radians(c.fovYDeg), aspect, 1e-3 * dist, 1e4 * dist);
    return glm::mat4(proj * view);
}

std::vector<glm::vec3> boxEdges(const Bounds3& box) {
    std::vector<glm::vec3> edges;
    for (int a = 0; a < 8; ++a)
        for (int axis = 0; axis < 3; ++axis)
            if (!((a >> axis) & 1)) {
                edges.emplace_back(box.corner(a));
                edges.emplace_back(box.corner(a | (1 << axis)));
            }
    return edges;
}

void paintSoftware(QPainter& p, const PaneContent& c, const QSize& size) {
    p.fillRect(QRect(QPoint(0, 0), size), QColor::fromRgbF(0.12f, 0.12f, 0.13f));
    if (!c.image.isNull())
        p.drawImage(QRect(QPoint(0, 0), size), c.image);
    const double aspect = size.height() > 0 ? double(size.width()) / size.height() : 1.0;
    const glm::mat4 vp = viewProjection(c.camera, aspect);
    if (c.linetree) {
        p.setCompositionMode(QPainter::CompositionMode_Plus);  // overlapping cells add up
        paintLines(p, c.linetree->front, vp, size, kFrontColour);
        paintLines(p, c.linetree->back, vp, size, kBackColour);
        p.setCompositionMode(QPainter::CompositionMode_SourceOver);
    }
    if (c.box)
        paintLines(p, boxEdges(*c.box), vp, size, kBoxColour);
    paintMarks(p, c, size);
}

void paintMarks(QPainter& p, const PaneContent& c, const QSize& size) {
    p.setRenderHint(QPainter::Antialiasing);
    if (c.pin) {
        const double aspect = size.height() > 0 ? double(size.width()) / size.height() : 1.0;
        const glm::vec4 clip =
            viewProjection(c.camera, aspect) * glm::vec4(glm::vec3(*c.pin), 1.0f);
        if (clip.w > 0.0f) {
            const QPointF at((clip.x / clip.w * 0.5 + 0.5) * size.width(),
                             (0.5 - clip.y / clip.w * 0.5) * size.height());
            p.setPen(QPen(Qt::black, 3));
            p.setBrush(QColor(255, 210, 40));
            p.drawLine(at + QPointF(0, 7), at + QPointF(0, 18));
            p.drawEllipse(at, 7, 7);
        }
    }
    if (!c.caption.isEmpty()) {
        // Wrapped: a caption that says why a scene cannot render is longer than a pane. On a
        // dark panel, so that it reads over a bright image (the paths view's yellow).
        const QRectF area(8, 5, std::max(0, size.width() - 16), std::max(0, size.height() - 10));
        const int flags = Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap;
        const QRectF text = p.boundingRect(area, flags, c.caption);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(0, 0, 0, 140));
        p.drawRoundedRect(text.adjusted(-4, -1, 4, 1), 3, 3);
        p.setPen(Qt::white);
        p.drawText(area, flags, c.caption);
    }
    if (!c.legend.empty())
        paintLegend(p, c.legend, size);
}

}  // namespace irt::ui
