// SPDX-License-Identifier: MIT
//
// The viewport's input: mouse navigation and picking (through the panes' event filter),
// walk mode and the keys. Navigation maths is in navigation.cpp.
#include "viewport/viewport.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>

#include "viewport/navigation.h"
#include "viewport/pixel_inspector.h"
#include "viewport/view_pane.h"

namespace irt::ui {
namespace {

constexpr int kClickSlop = 4;  ///< pixels a press may move and still be a click

}  // namespace

double Viewport::sceneSize() const {
    if (latest_) {
        const Bounds3 b = latest_->state->scene().bounds();
        if (!b.isEmpty())
            return std::max(1e-3, glm::length(b.diagonal()));
    }
    return std::max(1e-3, glm::length(camera_.eye - camera_.target));
}

void Viewport::setWalkMode(bool on) {
    if (on == walk_)
        return;
    walk_ = on;
    keys_.clear();
    if (on) {
        endPlayback(true, "ended: walk mode");  // walks start from the scene's camera
        walkClock_.start();
        walkTimer_.start();
        Q_EMIT message("Walk mode: W A S D move, Q E down and up, drag to look; F or Esc leaves.");
    } else {
        walkTimer_.stop();
    }
}

void Viewport::moveOfKind(Move kind) {
    if (std::exchange(lastMove_, kind) != kind)
        Q_EMIT navigationStarted();
}

void Viewport::walkStep() {
    const double dt = std::min(0.1, walkClock_.restart() / 1000.0);
    double f = 0, r = 0, u = 0;
    if (keys_.count(Qt::Key_W))
        f += 1;
    if (keys_.count(Qt::Key_S))
        f -= 1;
    if (keys_.count(Qt::Key_D))
        r += 1;
    if (keys_.count(Qt::Key_A))
        r -= 1;
    if (keys_.count(Qt::Key_E))
        u += 1;
    if (keys_.count(Qt::Key_Q))
        u -= 1;
    if (f == 0 && r == 0 && u == 0)
        return;
    moveOfKind(Move::Walk);
    // A quarter of the scene's diagonal per second at speed 1.
    moveCamera(walk(camera_, f, r, u, 0.25 * sceneSize() * settings_.navigationSpeed * dt), true);
}

void Viewport::keyPressEvent(QKeyEvent* event) {
    const int k = event->key();
    if (k == Qt::Key_F && !event->isAutoRepeat()) {
        setWalkMode(!walk_);
        return;
    }
    if (k == Qt::Key_Escape) {
        if (walk_)
            setWalkMode(false);
        else
            stopRendering();
        return;
    }
    if (walk_ && (k == Qt::Key_W || k == Qt::Key_A || k == Qt::Key_S || k == Qt::Key_D ||
                  k == Qt::Key_Q || k == Qt::Key_E)) {
        keys_.insert(k);
        return;
    }
    QWidget::keyPressEvent(event);
}

void Viewport::keyReleaseEvent(QKeyEvent* event) {
    if (walk_ && !event->isAutoRepeat())
        keys_.erase(event->key());
    QWidget::keyReleaseEvent(event);
}

void Viewport::focusOutEvent(QFocusEvent* event) {
    // A key held while focus leaves (a click on a dock, another window) is never released
    // here: walking would go on by itself.
    keys_.clear();
    QWidget::focusOutEvent(event);
}

bool Viewport::eventFilter(QObject* watched, QEvent* event) {
    if (watched != main_ && watched != side_)
        return QWidget::eventFilter(watched, event);
    auto* pane = static_cast<ViewPane*>(watched);
    switch (event->type()) {
        case QEvent::MouseButtonPress: {
            auto* e = static_cast<QMouseEvent*>(event);
            setFocus();
            fly_.stop();
            press_ = last_ = e->position().toPoint();
            button_ = e->button();
            dragged_ = false;
            lastMove_ = Move::Drag;
            Q_EMIT navigationStarted();
            return true;
        }
        case QEvent::MouseMove: {
            auto* e = static_cast<QMouseEvent*>(event);
            if (button_ == Qt::NoButton)
                return false;
            const QPoint p = e->position().toPoint();
            if ((p - press_).manhattanLength() > kClickSlop)
                dragged_ = true;
            if (!dragged_)
                return true;
            const QPoint d = p - last_;
            last_ = p;
            const double speed = settings_.navigationSpeed;
            const bool shift = e->modifiers() & Qt::ShiftModifier;
            if (walk_)
                moveCamera(look(camera_, d.x(), d.y(), speed), true);
            else if (button_ == Qt::MiddleButton || (button_ == Qt::LeftButton && shift))
                moveCamera(pan(camera_, d.x(), d.y(), pane->height(), speed), true);
            else if (button_ == Qt::LeftButton)
                moveCamera(orbit(camera_, d.x(), d.y(), speed), true);
            return true;
        }
        case QEvent::MouseButtonRelease: {
            auto* e = static_cast<QMouseEvent*>(event);
            if (e->button() != button_)
                return true;
            button_ = Qt::NoButton;
            lastMove_ = Move::None;  // whatever comes next is a gesture of its own
            if (!dragged_ && e->button() == Qt::LeftButton && pane == main_)
                clicked(e->position().toPoint());
            return true;
        }
        case QEvent::Wheel: {
            auto* e = static_cast<QWheelEvent*>(event);
            fly_.stop();
            const double steps = e->angleDelta().y() / 120.0;
            if (steps != 0.0) {
                moveOfKind(Move::Wheel);
                moveCamera(dolly(camera_, steps, settings_.navigationSpeed), true);
            }
            return true;
        }
        default:
            return QWidget::eventFilter(watched, event);
    }
}

void Viewport::clicked(const QPoint& panePos) {
    if (!latest_)
        return;
    const QSize render = renderSize();
    const double x = (panePos.x() + 0.5) * render.width() / std::max(1, main_->width());
    const double y = (panePos.y() + 0.5) * render.height() / std::max(1, main_->height());
    Q_EMIT objectPicked(
        pickObject(latest_->state->scene(), camera_, render.width(), render.height(), x, y));
    if (latestFull_ && latestFull_->camera == camera_ && latestFull_->request >= sceneRequest_) {
        const Image& image = latestFull_->frame.frame.image;
        const int px = std::clamp(int(x * image.width() / render.width()), 0, image.width() - 1);
        const int py = std::clamp(int(y * image.height() / render.height()), 0, image.height() - 1);
        Q_EMIT pixelInspected(inspectPixel(*latestFull_, px, py));
    }
}

}  // namespace irt::ui
