// SPDX-License-Identifier: MIT
//
// StatsDock: the Render statistics panel. It shows the last RenderStats it was given:
// renderer, fps, frame time and size, the fraction of pixels per path, ε, memory and the
// interpolants built, and what the last edit did (kind, interpolants invalidated and
// re-weighted, the time to find them, the latency from the edit to its refined frame).
#pragma once

#include <QLabel>
#include <QWidget>
#include <optional>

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
    /// Another document is open (New, Open, recovery): its edits start afresh.
    void forgetLastEdit();

private:
    RenderStats stats_;
    std::optional<EditSummary> lastEdit_;  ///< kept after the edit's frames have passed
    QLabel* label_;
};

}  // namespace irt::studio
