// SPDX-License-Identifier: MIT
//
// StatsDock: the Render statistics panel. It shows the last RenderStats it was given:
// renderer, fps, frame time and size, the fraction of pixels per path, ε, memory and the
// interpolants built.
#pragma once

#include <QLabel>
#include <QWidget>

#include "studio/viewport_link.h"

namespace irt::studio {

class StatsDock : public QWidget {
    Q_OBJECT
public:
    explicit StatsDock(QWidget* parent = nullptr);
    const RenderStats& stats() const { return stats_; }
    QString text() const { return label_->text(); }

public Q_SLOTS:
    void setStats(const irt::studio::RenderStats& stats);

private:
    RenderStats stats_;
    QLabel* label_;
};

}  // namespace irt::studio
